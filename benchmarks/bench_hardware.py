"""Where each law's stability ends on the hardware-like plant: the sweep of
``examples/hardware_limits.toml`` (harmonic-drive preset; command delay 0–4 ms × encoder
resolution 12–19 bit on every joint; the three laws with their harmonic-drive gains).

Writes ``docs/figures/hardware_limits.png`` (one panel per law: the walked fraction of the
12 s default walk per cell, a tick where it was a ``walk_success``) and
``docs/results/hardware_limits.md``. Not a timed benchmark; figures depend on the machine
(the walks are chaotic), see ``docs/results/spread.md``.

    python benchmarks/bench_hardware.py [--workers 2] [--from DIR]
"""

from __future__ import annotations

import argparse
import csv
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SPEC = ROOT / "examples" / "hardware_limits.toml"
LAWS = ("pid", "tde-ipid", "tde-ipidesmc")
DELAY = "plant.parameters.actuation_delay"


def _bits(case: str) -> int:
    return int(case.split()[1])  # "encoder 14 bit"


def _cells(rows: list[dict[str, str]]) -> dict[str, dict[tuple[int, float], dict[str, str]]]:
    out: dict[str, dict[tuple[int, float], dict[str, str]]] = {k: {} for k in LAWS}
    for r in rows:
        out[r["controller.type"]][(_bits(r["case"]), float(r[DELAY]))] = r
    return out


def _walked(r: dict[str, str]) -> float:
    """Fraction of the walk's time before it ended [-] (1 for a completed walk)."""
    if r["status"] == "completed":
        return 1.0
    t = r.get("fall_time_s") or ""
    return float(t) / 12.04 if t else 0.0


def _label(r: dict[str, str], unit: str) -> str:
    """✓ for a walk_success, "ends ✗" for a walk that ran to its end without success (a
    swing not landed, or short of the distance), else the fall time."""
    if r["walk_success"] == "true":
        return "✓"
    if r["status"] == "completed":
        return "ends ✗"
    return f"{_walked(r) * 12.04:.1f}{unit}"


def write_figure(cells: dict, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    bits = sorted({b for c in cells.values() for b, _ in c})
    delays = sorted({d for c in cells.values() for _, d in c})
    fig, axes = plt.subplots(1, len(LAWS), figsize=(11, 3.4), sharey=True,
                             constrained_layout=True)
    for ax, law in zip(axes, LAWS):
        grid = np.full((len(bits), len(delays)), np.nan)
        for (b, d), r in cells[law].items():
            grid[bits.index(b), delays.index(d)] = _walked(r)
        im = ax.imshow(grid, origin="lower", vmin=0.0, vmax=1.0, cmap="RdYlGn",
                       aspect="auto")
        for (b, d), r in cells[law].items():
            ax.text(delays.index(d), bits.index(b), _label(r, "s"), ha="center",
                    va="center", fontsize=8)
        ax.set_xticks(range(len(delays)), [f"{d * 1e3:g}" for d in delays])
        ax.set_yticks(range(len(bits)), [str(b) for b in bits])
        ax.set_xlabel("command delay [ms]")
        ax.set_title(law)
    axes[0].set_ylabel("encoder resolution [bit]")
    fig.colorbar(im, ax=axes, label="fraction of the 12 s walk walked")
    fig.suptitle("Harmonic-drive plant: where each law's walk ends (✓ walk_success, else "
                 "fall time)", fontsize=10)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_table(cells: dict, path: Path) -> None:
    bits = sorted({b for c in cells.values() for b, _ in c})
    delays = sorted({d for c in cells.values() for _, d in c})
    lines = ["# Hardware limits: walk_success (✓) or fall time [s], harmonic-drive preset",
             "", "Machine-dependent (chaotic walks): `python benchmarks/bench_hardware.py`.",
             ""]
    for law in LAWS:
        lines += [f"## {law}", "", "| encoder \\ delay | "
                  + " | ".join(f"{d * 1e3:g} ms" for d in delays) + " |",
                  "|---" * (len(delays) + 1) + "|"]
        for b in bits:
            row = []
            for d in delays:
                r = cells[law].get((b, d))
                row.append("–" if r is None else _label(r, " s"))
            lines.append(f"| {b} bit | " + " | ".join(row) + " |")
        lines.append("")
    path.write_text("\n".join(lines))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--from", dest="src", type=Path, default=None,
                    help="an existing sweep directory of the spec (no walks)")
    ap.add_argument("--out", type=Path, default=Path("results/hardware_limits"))
    args = ap.parse_args()
    src = args.src
    if src is None:
        src = args.out
        subprocess.run([sys.executable, "-m", "orchestrator.cli", "sweep", str(SPEC),
                        "--out", str(src), "--workers", str(args.workers), "--no-plots"],
                       check=True, cwd=ROOT)
    with open(src / "sweep.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    cells = _cells(rows)
    write_figure(cells, ROOT / "docs" / "figures" / "hardware_limits.png")
    write_table(cells, ROOT / "docs" / "results" / "hardware_limits.md")
    for law in LAWS:
        ok = sum(r["walk_success"] == "true" for r in cells[law].values())
        print(f"{law}: {ok}/{len(cells[law])} cells walk")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

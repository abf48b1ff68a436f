"""Push capacity of every law on both plant presets, step adjustment off and on:
``exocosim push-capacity`` per preset (ideal to 5 N·s, harmonic-drive to 10 N·s, 0 and
20 kg, four directions), then one table and one polar plot of both.

Writes ``docs/results/push_capacity.md`` and ``docs/figures/push_capacity.png``. Not a
timed benchmark; the walks are chaotic, so a capacity moves by about a bracket from one
CPU to the next (``docs/results/spread.md``).

    python benchmarks/bench_push_capacity.py [--workers 2] [--out DIR]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from _results import write_results  # benchmarks/_results.py

from orchestrator.exo.push.capacity import DIRECTIONS, CellResult, PushSetup, read_results
from orchestrator.exo.push.figure import write_polar_figure

ROOT = Path(__file__).resolve().parents[1]
PRESETS = (("ideal", 5.0), ("harmonic-drive", 10.0))
"""Each preset and its bisection tolerance [N·s]."""


def _fmt(r: CellResult, setup: PushSetup) -> str:
    v = r.capacity_Ns(setup)
    return f"≥ {v:.0f}" if r.search.at_least else f"{v:.0f}"


def main() -> int:
    """Run (or resume) both presets' bisections, then write the table and the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "push_capacity")
    args = ap.parse_args()
    cells, rows, tols = [], {}, []
    for preset, tol in PRESETS:
        out = args.out / preset
        cmd = [sys.executable, "-m", "orchestrator.cli", "push-capacity", "--actuators", preset,
               "--tolerance", str(tol), "--max-impulse", "80", "--workers", str(args.workers),
               "--resume", "--no-plots", "--out", str(out)]
        subprocess.run(cmd, check=True, cwd=ROOT)
        res, setup = read_results(out / "push_capacity.json")
        cells += res
        tols.append(f"{preset} {tol:g} N·s")
        for r in res:
            c = r.cell
            key = (c.law, c.actuators, f"{c.load:g}", "on" if c.step_adjust else "off")
            rows.setdefault(key, {})[c.direction] = _fmt(r, setup)
    md = write_results(
        "push_capacity", ["law", "actuators", "load [kg]", "step adjustment",
                          *(f"{d} [N·s]" for d in DIRECTIONS)],
        [[*k, *(v.get(d, "") for d in DIRECTIONS)] for k, v in rows.items()],
        note=(f"Largest impulse of a {setup.duration:g} s pelvis push at t = "
              f"{setup.push_time:g} s that the walk survives (walk_success), by bisection "
              f"over the force to {', '.join(tols)}; \"≥\": the largest impulse tried "
              f"({setup.max_impulse:g} N·s) survived. Chaotic walks: about one bracket "
              "moves between CPUs."))
    fig = write_polar_figure(cells, setup, ROOT / "docs" / "figures" / "push_capacity.png")
    print(f"wrote {md} and {fig}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

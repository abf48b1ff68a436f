"""Memory of long runs and of repeated plant FMU lifecycles (RSS, fresh processes).

Usage::

    python benchmarks/bench_memory.py [--steps 145] [--cycles 100] [--fmu dist/ExoPlant.fmu]
                                      [--plot docs/figures/reliability_memory.png]

Prints (1) RSS every 10 simulated seconds of a fixed-base run tracking the planned walk of
``--steps`` steps against the bytes of recorded rows, and the growth beyond them; (2) RSS
after ``--cycles`` plant FMU lifecycles in one process, per lifecycle. The probes are
:mod:`tests.reliability.memory_probe`; RSS is ``VmRSS`` from ``/proc/self/status`` [MB].
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MB = 2 ** 20


def _probe(*args: str) -> dict:
    r = subprocess.run([sys.executable, "-m", "tests.reliability.memory_probe", *args],
                       cwd=REPO, capture_output=True, text=True, check=False)
    if r.returncode != 0:
        raise SystemExit(f"probe {args[0]} failed: {r.stderr[-2000:]}")
    return json.loads(r.stdout.strip().splitlines()[-1])


def main() -> int:
    """Run both probes and print the tables."""
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--fmu", type=Path, default=REPO / "dist" / "ExoPlant.fmu")
    p.add_argument("--steps", type=int, default=145, help="gait steps (145 → 120.04 s)")
    p.add_argument("--cycles", type=int, default=100, help="FMU lifecycles")
    p.add_argument("--plot", type=Path, default=None, help="write a PNG of both probes")
    a = p.parse_args()
    if not a.fmu.is_file():
        raise SystemExit(f"{a.fmu} does not exist (bash build_fmu.sh)")
    with tempfile.TemporaryDirectory() as out:
        d = _probe("long", str(a.fmu), str(a.steps), out)
    print(f"long run: {d['status']}, {d['sim_time_s']:.2f} s simulated in {d['wall_s']:.1f} s "
          f"wall, {d['rows']} rows x {d['row_bytes']} B")
    print(f"{'t [s]':>8} {'RSS [MB]':>10} {'rows [MB]':>10}")
    for t, k, rss in d["checkpoints"]:
        print(f"{t:8.0f} {rss / MB:10.1f} {k * d['row_bytes'] / MB:10.1f}")
    (_, k0, r0), (_, k1, r1) = d["checkpoints"][0], d["checkpoints"][-1]
    rows = (k1 - k0) * d["row_bytes"]
    print(f"growth first→last checkpoint: RSS {(r1 - r0) / MB:.1f} MB, rows {rows / MB:.1f} MB, "
          f"beyond the rows {(r1 - r0 - rows) / MB:+.1f} MB")
    c = _probe("instances", str(a.fmu), str(a.cycles))
    rss = c["rss"]
    warm = min(10, len(rss) - 1)
    per = (rss[-1] - rss[warm - 1]) / (len(rss) - warm)
    print(f"{a.cycles} FMU lifecycles: {c['wall_s'] / a.cycles * 1e3:.0f} ms each; RSS "
          f"{rss[0] / MB:.1f} → {rss[-1] / MB:.1f} MB; after {warm} warm-up: "
          f"{per / MB:.3f} MB per lifecycle; alive {c['alive']}; slave classes "
          f"{c['slave_classes']}; stale sys.path entries {c['stale_sys_path']}")
    if a.plot is not None:
        _plot(a.plot, d, c)
        print(f"figure -> {a.plot}")
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_memory_long", ["simulated time [s]", "RSS [MB]", "recorded rows [MB]"],
                  [(f"{t:.0f}", f"{r / MB:.1f}", f"{k * d['row_bytes'] / MB:.1f}")
                   for t, k, r in d["checkpoints"]],
                  note=f"Fixed-base run tracking a {a.steps}-step planned walk: {d['status']}, "
                       f"{d['sim_time_s']:.2f} s simulated in {d['wall_s']:.1f} s wall, "
                       f"{d['rows']} rows × {d['row_bytes']} B. Growth first → last checkpoint: "
                       f"RSS {(r1 - r0) / MB:.1f} MB, rows {rows / MB:.1f} MB, beyond the rows "
                       f"{(r1 - r0 - rows) / MB:+.1f} MB.")
    write_results("bench_memory_lifecycles", ["quantity", "value"], [
        ("plant FMU lifecycles in one process", a.cycles),
        ("wall time per lifecycle [ms]", f"{c['wall_s'] / a.cycles * 1e3:.0f}"),
        ("RSS first → last [MB]", f"{rss[0] / MB:.1f} → {rss[-1] / MB:.1f}"),
        (f"RSS growth per lifecycle after {warm} warm-up [MB]", f"{per / MB:.3f}"),
        ("`ExoPlantSlave` / `ExoPlant` instances alive after the last",
         " / ".join(str(c["alive"][k]) for k in ("ExoPlantSlave", "ExoPlant"))),
        ("`ExoPlantSlave` classes alive", c["slave_classes"]),
        ("stale `sys.path` entries", c["stale_sys_path"]),
    ], note="Each lifecycle: archive check, extraction, library load, instantiate, "
            "initialise, 10 steps, terminate, free, library unload.")
    return 0


def _plot(path: Path, d: dict, c: dict) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.4))
    t = [cp[0] for cp in d["checkpoints"]]
    rss = [cp[2] / MB for cp in d["checkpoints"]]
    base = rss[0] - d["checkpoints"][0][1] * d["row_bytes"] / MB
    rows = [base + cp[1] * d["row_bytes"] / MB for cp in d["checkpoints"]]
    ax1.plot(t, rss, "o-", label="RSS")
    ax1.plot(t, rows, "--", label="RSS(10 s) + rows written since")
    ax1.set(xlabel="simulated time [s]", ylabel="[MB]",
            title=f"{d['sim_time_s']:.0f} s fixed-base run, {d['row_bytes'] // 8} columns")
    ax1.legend(fontsize=8)
    ax2.plot(range(1, len(c["rss"]) + 1), [r / MB for r in c["rss"]], ".-")
    ax2.set(xlabel="plant FMU lifecycles in one process [-]", ylabel="RSS [MB]",
            title="instantiate … free, unload")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


if __name__ == "__main__":
    sys.exit(main())

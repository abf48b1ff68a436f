"""What ``[master] event_detection = true`` changes in the default walk.

The default walk (``exocosim run``) with fixed plant steps and with the plant's steps ended
at each contact flag's rise (:mod:`orchestrator.cosim.events`: FMU-state rollback and
bisection to h/1024), through ``ExoPlant.fmu`` and ``ExoPlant3.fmu``. Printed and written to
``docs/results/bench_events.md``: events located, wall time per step, the walking metrics
of summary.json that differ, and the largest joint-angle difference between the two runs.
Run: ``python benchmarks/bench_events.py [--dist dist]`` (``bash build_fmu.sh`` first).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
METRICS = ("steps_completed", "walk_success", "distance_walked_m", "landing_error_rms_m", "landing_error_max_m",
           "zmp_error_rms_m", "cop_in_support_fraction", "min_pelvis_height_m")


def _walk(fmu: Path, events: bool):
    from orchestrator.exo.scenario import run_scenario, scenario_from_mapping

    return run_scenario(scenario_from_mapping({
        "plant": {"fmu": str(fmu)}, "master": {"event_detection": events},
        "output": {"figures": False}}))


def main() -> int:
    """Run the four walks, print and write docs/results/bench_events.md."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dist", type=Path, default=REPO / "dist")
    a = p.parse_args()
    runs = {(name, ev): _walk(a.dist / f"{name}.fmu", ev)
            for name in ("ExoPlant", "ExoPlant3") for ev in (False, True)}
    same = all(np.array_equal(runs["ExoPlant", ev].result.records[n],
                              runs["ExoPlant3", ev].result.records[n])
               for ev in (False, True) for n in runs["ExoPlant", ev].result.records.dtype.names)
    fixed, ev = runs["ExoPlant", False], runs["ExoPlant", True]
    q = [f"plant.q[{i}]" for i in range(1, 11)]
    dq = max(float(np.max(np.abs(fixed.result.records[n] - ev.result.records[n]))) for n in q)
    rows: list[list[object]] = []
    for label, r in (("fixed steps", fixed), ("event_detection = true", ev)):
        res = r.result
        rows.append([label, res.status, len(res.events),
                     f"{res.wall_time / max(res.n_steps, 1) * 1e6:.0f}",
                     *(f"{r.summary.get(m, float('nan')):.4g}"
                       if isinstance(r.summary.get(m), float) else r.summary.get(m)
                       for m in METRICS)])
    print("\n".join(" | ".join(map(str, row)) for row in rows))
    print(f"max |q(event) - q(fixed)| = {dq:.3g} rad; FMI 3 runs equal FMI 2 runs: {same}")
    if ev.result.events:
        print("first events:", ev.result.events[:4])
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_events", ("run", "status", "events located", "µs per step, wall",
                                   *METRICS), rows,
                  note=(f"The default walk through ExoPlant.fmu; the largest joint-angle "
                        f"difference between the two runs is {dq:.3g} rad. Through "
                        f"ExoPlant3.fmu the same two runs are "
                        f"{'bit-identical to these' if same else 'different from these'}."))
    return 0


if __name__ == "__main__":
    sys.exit(main())

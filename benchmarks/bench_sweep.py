"""Sweep throughput on Dask: N identical short runs in-process, on 1 and on 2 workers.

Usage::

    python benchmarks/bench_sweep.py [--runs 8] [--stop 1.0] [--base fixed]

Each run is the default exoskeleton scenario (``dist/ExoPlant.fmu``) with the given base and
stop time; the runs differ only in ``disturbance.seed`` (no noise, so they compute the same
thing but have distinct run ids). In one invocation it measures

- the in-process loop: ``execute_run`` called N times (the same work a worker does);
- ``run_sweep`` on a ``LocalCluster`` with 1 worker, then with 2 workers (clusters started
  and warmed, i.e. modules imported in the workers, before the clock starts; start-up time
  reported separately);

and prints runs/minute, the 2-vs-1-worker throughput ratio (target ≥ 1.7 on 2 cores) and
Dask's per-run overhead = (sweep wall time on 1 worker − Σ in-worker run times) / N as a
fraction of the mean run time (target ≤ 5 %).
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path


def _warm() -> bool:
    import controller.factory  # noqa: F401
    import fmpy  # noqa: F401
    import orchestrator.scenario  # noqa: F401
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--stop", type=float, default=1.0, help="stop time of each run [s]")
    ap.add_argument("--base", choices=("fixed", "floating"), default="fixed")
    args = ap.parse_args()

    from orchestrator.scenario.build import ensure_exo_fmu
    from orchestrator.sweep import (dask_client, execute_run, plan_runs, run_sweep,
                                    sweep_spec_from_mapping, validate_runs)

    ensure_exo_fmu()
    load0 = os.getloadavg()
    spec = sweep_spec_from_mapping({
        "set": {"plant.base": args.base, "master.stop_time": args.stop},
        "grid": {"disturbance.seed": list(range(args.runs))}})
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        out = Path(tmp)
        execute_run(tasks[0], str(out / "warm"))  # imports, FMU extraction caches
        t0 = time.perf_counter()
        rows = [execute_run(t, str(out / "inproc")) for t in tasks]
        t_inproc = time.perf_counter() - t0
        run_times = [r["run_wall_s"] for r in rows]
        statuses = {r["status"] for r in rows}
        results = {}
        for n in (1, 2):
            t_start = time.perf_counter()
            with dask_client(workers=n) as client:
                client.run(_warm)
                t_up = time.perf_counter() - t_start
                t0 = time.perf_counter()
                outcome = run_sweep(client, tasks, out / f"dask{n}", spec.varied)
                wall = time.perf_counter() - t0
            inside = [r["run_wall_s"] for r in outcome.rows if r["run_wall_s"] is not None]
            results[n] = (wall, t_up, inside, {r["status"] for r in outcome.rows})
    mean_run = statistics.mean(run_times)
    load = os.getloadavg()
    print(f"machine: {os.cpu_count()} cores, load average {load0[0]:.1f} before / "
          f"{load[0]:.1f} after (other processes share the cores)")
    print(f"{args.runs} runs of the exoskeleton scenario, base {args.base}, "
          f"stop {args.stop:g} s, h = 1 ms (statuses {sorted(statuses)})")
    print(f"  in-process loop : {t_inproc:7.2f} s  {60 * args.runs / t_inproc:7.1f} runs/min  "
          f"(mean run {mean_run:.3f} s)")
    for n, (wall, t_up, inside, st) in results.items():
        print(f"  Dask {n} worker{'s' if n > 1 else ' '}  : {wall:7.2f} s  "
              f"{60 * args.runs / wall:7.1f} runs/min  (cluster start + warm-up {t_up:.1f} s, "
              f"mean in-worker run {statistics.mean(inside):.3f} s, statuses {sorted(st)})")
    w1, _, in1, _ = results[1]
    w2 = results[2][0]
    overhead = (w1 - sum(in1)) / args.runs
    print(f"  throughput ratio 2 vs 1 worker: {w1 / w2:.2f}x (target >= 1.7)")
    print(f"  Dask per-run overhead: {1e3 * overhead:.1f} ms = "
          f"{100 * overhead / statistics.mean(in1):.1f} % of a run (target <= 5 %)")
    print(f"  1 worker vs in-process loop: {100 * (w1 / t_inproc - 1):+.1f} % wall time")


if __name__ == "__main__":
    main()

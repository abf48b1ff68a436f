"""Sweep throughput on Dask: N identical short runs in-process, on 1 and on 2 workers.

Usage::

    python benchmarks/bench_sweep.py [--runs 8] [--stop 1.0] [--base fixed] [--repeat 2]

Each run is the default exoskeleton scenario (``dist/ExoPlant.fmu``) with the given base and
stop time; the runs differ only in ``disturbance.seed`` (no noise, so they compute the same
thing but have distinct run ids). In one invocation it measures

- the in-process loop: ``execute_run`` called N times (the same work a worker does);
- ``run_sweep`` on a ``LocalCluster`` with 1 worker and on one with 2 workers (both started
  and warmed — one run done in every worker process, as in this process — before any clock
  starts; warm-up time reported separately), alternating ``--repeat`` times, best kept;

and prints runs/minute, the 2-vs-1-worker throughput ratio (target ≥ 1.7 on 2 cores),
Dask's per-run overhead = (sweep wall time on 1 worker − Σ in-worker run times) / N as a
fraction of the mean run time (target ≤ 5 %), and the share of a core each in-worker run got
(CPU time / wall time) with the machine's load average, since other processes on a shared
machine take cores away from the workers.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any


def _warm(task: Any, out: str) -> bool:
    """One run in this worker process: imports, FMU loading, first-call caches."""
    from orchestrator.exo.sweep import execute_run
    execute_run(task, out)
    return True


def _sweep(client: Any, tasks: list, out: Path, varied: tuple) -> tuple[float, list, list]:
    from orchestrator.exo.sweep import run_sweep
    t0 = time.perf_counter()
    outcome = run_sweep(client, tasks, out, varied)
    wall = time.perf_counter() - t0
    rows = outcome.rows
    return wall, [r["run_wall_s"] for r in rows], [r["run_cpu_s"] for r in rows]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--stop", type=float, default=1.0, help="stop time of each run [s]")
    ap.add_argument("--base", choices=("fixed", "floating"), default="fixed")
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()

    from orchestrator.exo.scenario.build import ensure_exo_fmu
    from orchestrator.exo.sweep import (
        dask_client,
        execute_run,
        plan_runs,
        sweep_spec_from_mapping,
        validate_runs,
    )

    ensure_exo_fmu()
    spec = sweep_spec_from_mapping({
        "set": {"plant.base": args.base, "master.stop_time": args.stop},
        "grid": {"disturbance.seed": list(range(args.runs))}})
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    load0 = os.getloadavg()
    best: dict[int, tuple[float, list, list]] = {}
    with tempfile.TemporaryDirectory(prefix="bench_sweep_") as tmp:
        out = Path(tmp)
        execute_run(tasks[0], str(out / "warm"))  # imports in this process
        t0, c0 = time.perf_counter(), time.process_time()
        rows = [execute_run(t, str(out / "inproc")) for t in tasks]
        t_inproc, cpu_inproc = time.perf_counter() - t0, time.process_time() - c0
        statuses = sorted({r["status"] for r in rows})
        ups = {}
        with dask_client(workers=1) as c1, dask_client(workers=2) as c2:
            for n, c in ((1, c1), (2, c2)):
                t0 = time.perf_counter()
                c.run(_warm, tasks[0], str(out / "warm"))
                ups[n] = time.perf_counter() - t0
            for r in range(args.repeat):
                for n, c in ((1, c1), (2, c2)):
                    res = _sweep(c, tasks, out / f"dask{n}_{r}", spec.varied)
                    if n not in best or res[0] < best[n][0]:
                        best[n] = res
    load = os.getloadavg()
    mean_run = statistics.mean(r["run_wall_s"] for r in rows)
    print(f"machine: {os.cpu_count()} cores, load average {load0[0]:.1f} before / "
          f"{load[0]:.1f} after")
    print(f"{args.runs} runs of the exoskeleton scenario, base {args.base}, stop "
          f"{args.stop:g} s, h = 1 ms (statuses {statuses}), best of {args.repeat}")
    print(f"  in-process loop : {t_inproc:7.2f} s  {60 * args.runs / t_inproc:6.1f} runs/min  "
          f"mean run {mean_run:.3f} s, CPU share {cpu_inproc / t_inproc:.2f}")
    for n, (wall, walls, cpus) in best.items():
        share = sum(cpus) / sum(walls)
        print(f"  Dask {n} worker{'s' if n > 1 else ' '}  : {wall:7.2f} s  "
              f"{60 * args.runs / wall:6.1f} runs/min  mean in-worker run "
              f"{statistics.mean(walls):.3f} s (median {statistics.median(walls):.3f}), CPU share per run {share:.2f} "
              f"(warm-up {ups[n]:.1f} s)")
    w1, walls1, _ = best[1]
    w2 = best[2][0]
    overhead = (w1 - sum(walls1)) / args.runs
    print(f"  throughput ratio 2 vs 1 worker: {w1 / w2:.2f}x (target >= 1.7)")
    print(f"  Dask per-run overhead: {1e3 * overhead:.1f} ms = "
          f"{100 * overhead / statistics.mean(walls1):.1f} % of a run (target <= 5 %)")
    from _results import write_results  # benchmarks/_results.py
    shares = [sum(best[n][2]) / sum(best[n][1]) for n in (1, 2)]
    write_results("bench_sweep", (
        "runs", "in-process", "Dask, 1 worker", "Dask, 2 workers", "ratio 2 vs 1",
        "CPU share per run, 1 / 2 workers", "Dask per-run overhead",
    ), [(
        (f"{args.runs} × {args.stop:g} s sim, mean run {mean_run:.2f} s "
         f"(load {load0[0]:.1f} → {load[0]:.1f})"),
        f"{60 * args.runs / t_inproc:.0f} runs/min", f"{60 * args.runs / w1:.0f} runs/min",
        f"{60 * args.runs / w2:.0f} runs/min", f"{w1 / w2:.2f}×",
        f"{shares[0]:.2f} / {shares[1]:.2f}",
        f"{1e3 * overhead:.0f} ms = {100 * overhead / statistics.mean(walls1):.1f} %",
    )], note=f"Base {args.base}, h = 1 ms, best of {args.repeat}; targets: ratio ≥ 1.7 on "
             "2 cores, overhead ≤ 5 % of a run. A CPU share well below 1 means other "
             "processes took the workers' cores.")


if __name__ == "__main__":
    main()

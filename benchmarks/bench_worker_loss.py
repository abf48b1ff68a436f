"""What a worker killed mid-sweep costs: the same sweep with and without a SIGKILL.

Usage::

    python benchmarks/bench_worker_loss.py [--runs 8] [--stop 3.0] [--kill-after 2.0]

N default exoskeleton walks (``dist/ExoPlant.fmu`` in the workers' processes, as a sweep runs
it) of ``--stop`` seconds, differing only in ``disturbance.seed``, run with ``run_sweep`` on
a 2-worker ``LocalCluster``: once undisturbed, once with the worker of a running walk killed
with SIGKILL ``--kill-after`` seconds in (as the OOM killer would). Both clusters are started
and warmed before the clock starts. Printed: wall time of each sweep, their ratio, the
statuses and attempts (every run ``completed``, the killed one with 2 attempts).
"""

from __future__ import annotations

import argparse
import os
import signal
import tempfile
import threading
import time
from pathlib import Path
from typing import Any


def _tasks(n: int, stop: float) -> list[Any]:
    from orchestrator.exo.sweep import plan_runs, sweep_spec_from_mapping, validate_runs

    spec = sweep_spec_from_mapping({"set": {"master.stop_time": stop},
                                    "grid": {"disturbance.seed": list(range(n))}})
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    return tasks


def _kill_a_running_worker(client: Any, after: float, done: threading.Event,
                           killed: list[int]) -> None:
    """After ``after`` seconds, SIGKILL the process of a worker that is running a task."""
    if done.wait(after):
        return
    busy = [w for w, keys in client.processing().items() if keys]
    if not busy:
        return
    pid = client.run(os.getpid, workers=[busy[0]])[busy[0]]
    os.kill(pid, signal.SIGKILL)
    killed.append(pid)


def _sweep(tasks: list[Any], out: Path, kill_after: float | None) -> tuple[float, Any, list]:
    from orchestrator.exo.sweep import dask_client, execute_run, run_sweep

    with dask_client(workers=2) as client:
        client.run(execute_run, tasks[0], str(out / "warm"))  # imports, FMU, kernels
        done, killed = threading.Event(), []
        if kill_after is not None:
            threading.Thread(target=_kill_a_running_worker,
                             args=(client, kill_after, done, killed), daemon=True).start()
        t0 = time.perf_counter()
        outcome = run_sweep(client, tasks, out / "sweep", [])
        wall = time.perf_counter() - t0
        done.set()
    return wall, outcome, killed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--stop", type=float, default=3.0, help="simulated time per walk [s]")
    ap.add_argument("--kill-after", type=float, default=2.0, metavar="S")
    a = ap.parse_args()
    from orchestrator.exo.scenario.build import ensure_exo_fmu

    ensure_exo_fmu()
    tasks = _tasks(a.runs, a.stop)
    with tempfile.TemporaryDirectory() as tmp:
        quiet, q_out, _ = _sweep(tasks, Path(tmp) / "quiet", None)
        hit, h_out, killed = _sweep(tasks, Path(tmp) / "hit", a.kill_after)
    for name, wall, outcome in (("no kill", quiet, q_out), ("one worker killed", hit, h_out)):
        tries = sorted(r["attempts"] for r in outcome.rows)
        print(f"{name:18s} {wall:6.1f} s  statuses {sorted({r['status'] for r in outcome.rows})}"
              f"  attempts {tries}")
    quiet_rms = {r["run_id"]: r["summary"].get("rms_error_rad") for r in q_out.rows}
    same = all(r["summary"].get("rms_error_rad") == quiet_rms[r["run_id"]] for r in h_out.rows)
    print(f"killed pid {killed}; wall with / without the kill: {hit / quiet:.2f}x "
          f"({a.runs} walks of {a.stop} s on 2 workers, this machine); every run's RMS errors "
          f"equal the undisturbed sweep's: {same}")


if __name__ == "__main__":
    main()

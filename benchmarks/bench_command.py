"""The user's wait for the whole ``exocosim`` command, broken down (one run, ratios).

Usage::

    python benchmarks/bench_command.py [--repeat 3] [--no-write]

Measured, best of ``--repeat``, with Python's bytecode cache, numba's cache and the plan
cache warm (one ``exocosim run`` first; the plan cache is a fresh ``EXOCOSIM_CACHE_DIR`` of
this benchmark; ``PYTHONDONTWRITEBYTECODE`` is removed from the commands' environment, or
every import of the project's modules would compile their source).
The commands run the ``exocosim`` console script installed next to this interpreter (a
version manager's shim in front of it, like pyenv's, is not part of the command):

- ``exocosim --help``: wall and CPU time of the process;
- startup: ``exocosim run --stop 0.001 --no-figures`` (one communication step: process
  start, imports, planning, FMU loading, kernel cache loads, one step, tiny results);
- the floor under the startup: a bare process that imports the libraries a run needs
  (numpy, numba, dartpy, fmpy, pythonfmu, pyarrow) and loads one cached kernel (numba's
  CPU target, which imports scipy.linalg);
- ``exocosim run --no-figures`` and ``exocosim run`` (the default walk): the whole
  command's wall time against the master loop's own (``summary.json`` ``wall_time_s``);
- in this process, on the default walk's recorded results: writing ``results.csv``, the
  metrics (``summarize`` and the walking extension), the default figure set;
- a sweep of ``--sweep-runs`` default walks on a 2-worker ``LocalCluster`` (started, not
  warmed: a sweep pays the first run's imports in every worker): its wall time against the
  sum of the runs' loop times (``wall_time_s``) divided by the workers.

Targets (issue "Speed, second pass"): whole run ≤ 1.5× the loop (``--no-figures`` ≤ 1.2×),
startup ≤ 0.5 s, ``--help`` ≤ 0.3 s CPU, ``results.csv`` ≤ 0.2 s, metrics ≤ 0.1 s, figures
≤ 1 s, sweep ≤ 1.2× the loops per worker. Writes ``docs/results/bench_command.md``.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import time
from pathlib import Path
from typing import Any

from _results import write_results


def _exocosim() -> str:
    """The ``exocosim`` console script of this interpreter's installation."""
    script = Path(sysconfig.get_path("scripts")) / "exocosim"
    if script.is_file():
        return str(script)
    return shutil.which("exocosim") or sys.exit("exocosim is not installed (pip install -e .)")


def _command(args: list[str]) -> tuple[float, float]:
    """Wall and CPU time [s] of ``exocosim args`` in a fresh process."""
    exe = _exocosim()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([exe, *args], check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


_FLOOR = ("import numpy, numba, dartpy, fmpy, pythonfmu, pyarrow\n"
          "from controller._law_kernels import memory_rows\n"
          "memory_rows(1)\n")
"""The startup's floor: the run's libraries and one kernel from numba's cache."""


def _floor() -> tuple[float, float]:
    """Wall and CPU time [s] of a bare process running :data:`_FLOOR`."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", _FLOOR], check=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _best(fn: Any, repeat: int) -> Any:
    return min((fn() for _ in range(repeat)), key=lambda r: r[0])


def _in_process(out: Path) -> dict[str, float]:
    """Seconds of the post-processing steps on the default walk, in this process."""
    from orchestrator.cosim.recording import write_csv
    from orchestrator.exo.scenario import load_scenario, run_scenario
    from orchestrator.exo.scenario.extensions import PostContext, extensions
    from orchestrator.exo.scenario.metrics import summarize

    out.mkdir(parents=True, exist_ok=True)
    sr = run_scenario(load_scenario(None, {"output": {"dir": str(out)}}))
    rec = sr.result.records
    t = {}
    t0 = time.perf_counter()
    write_csv(out / "results.csv", rec)
    t["results.csv"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    summary = summarize(scenario=sr.scenario, result=sr.result, plan=sr.plan,
                        params=sr.params, wall_time=0.0)
    ctx = PostContext(scenario=sr.scenario, records=rec, summary=summary, out_dir=out,
                      plan=sr.plan, params=sr.params)
    for ext in extensions().values():
        if ext.summarize is not None:
            summary.update(ext.summarize(ctx))
    t["metrics"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    for ext in extensions().values():
        if ext.postprocess is not None:
            ext.postprocess(ctx)
    t["figures"] = time.perf_counter() - t0
    return t


def _sweep_ratio(n: int, out: Path) -> tuple[float, float]:
    """Wall time of a 2-worker sweep of ``n`` default walks [s] and Σ loop times / 2 [s]."""
    from orchestrator.exo.sweep import (
        dask_client,
        plan_runs,
        run_sweep,
        sweep_spec_from_mapping,
        validate_runs,
    )

    spec = sweep_spec_from_mapping({"grid": {"disturbance.seed": list(range(n))}})
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    with dask_client(workers=2) as client:
        t0 = time.perf_counter()
        outcome = run_sweep(client, tasks, out, [])
        wall = time.perf_counter() - t0
    loops = sum(r["summary"]["wall_time_s"] for r in outcome.rows)
    return wall, loops / 2


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--sweep-runs", type=int, default=8, metavar="N",
                    help="default walks in the sweep measurement (0: none)")
    ap.add_argument("--no-write", action="store_true", help="print only")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory(prefix="bench_command_") as tmp:
        tmp_p = Path(tmp)
        os.environ["EXOCOSIM_CACHE_DIR"] = str(tmp_p / "cache")  # inherited by all runs
        os.environ.pop("PYTHONDONTWRITEBYTECODE", None)  # as an installation has them
        _command(["run", "--no-figures", "--out", str(tmp_p / "warm")])  # numba cache warm
        help_wall, help_cpu = _best(lambda: _command(["--help"]), a.repeat)
        floor_wall, floor_cpu = _best(_floor, a.repeat)
        start_wall, _ = _best(lambda: _command(["run", "--stop", "0.001", "--no-figures",
                                                "--out", str(tmp_p / "start")]), a.repeat)

        def whole(figures: bool) -> tuple[float, float]:
            out = tmp_p / ("fig" if figures else "nofig")
            wall, _ = _command(["run", "--out", str(out)] + ([] if figures else
                                                             ["--no-figures"]))
            loop = json.loads((out / "summary.json").read_text())["wall_time_s"]
            return wall, loop

        nofig_wall, nofig_loop = _best(lambda: whole(False), a.repeat)
        fig_wall, fig_loop = _best(lambda: whole(True), a.repeat)
        steps = min((_in_process(tmp_p / f"post{i}") for i in range(a.repeat)),
                    key=lambda d: sum(d.values()))
        sweep = _sweep_ratio(a.sweep_runs, tmp_p / "sweep") if a.sweep_runs else None
    rows = [
        ("`exocosim --help`", f"{help_wall:.2f} s wall, {help_cpu:.2f} s CPU",
         "≤ 0.3 s CPU", "met" if help_cpu <= 0.3 else "not met"),
        ("startup (`run --stop 0.001 --no-figures`, whole process)", f"{start_wall:.2f} s",
         "≤ 0.5 s", "met" if start_wall <= 0.5 else "not met"),
        ("floor: the run's libraries imported and one cached kernel loaded (bare process)",
         f"{floor_wall:.2f} s wall, {floor_cpu:.2f} s CPU", "", ""),
        ("`run --no-figures` / its loop",
         f"{nofig_wall:.2f} / {nofig_loop:.2f} s = {nofig_wall / nofig_loop:.2f}×", "≤ 1.2×",
         "met" if nofig_wall <= 1.2 * nofig_loop else "not met"),
        ("`run` (figures) / its loop",
         f"{fig_wall:.2f} / {fig_loop:.2f} s = {fig_wall / fig_loop:.2f}×", "≤ 1.5×",
         "met" if fig_wall <= 1.5 * fig_loop else "not met"),
        ("`results.csv` written (default walk)", f"{steps['results.csv']:.2f} s", "≤ 0.2 s",
         "met" if steps["results.csv"] <= 0.2 else "not met"),
        ("metrics (summary + walking)", f"{steps['metrics']:.2f} s", "≤ 0.1 s",
         "met" if steps["metrics"] <= 0.1 else "not met"),
        ("default figure set", f"{steps['figures']:.2f} s", "≤ 1 s",
         "met" if steps["figures"] <= 1.0 else "not met"),
    ]
    if sweep is not None:
        rows.append((f"sweep of {a.sweep_runs} default walks, 2 workers / (Σ loops ÷ 2)",
                     f"{sweep[0]:.1f} / {sweep[1]:.1f} s = {sweep[0] / sweep[1]:.2f}×",
                     "≤ 1.2×", "met" if sweep[0] <= 1.2 * sweep[1] else "not met"))
    for r in rows:
        print(" | ".join(r))
    if not a.no_write:
        load = os.getloadavg()[0]
        path = write_results("bench_command", ("step", "measured", "target", ""), rows,
                             note=f"Best of {a.repeat}; bytecode, numba's and the plan cache warm; "
                                  f"load average {load:.1f} at the end; wall times depend "
                                  "on the machine.")
        print(f"-> {path}")


if __name__ == "__main__":
    main()

"""Sweeps that lose nothing when a worker dies: real Dask processes killed with SIGKILL, a
crash FMU that segfaults on every try, a separately started scheduler and workers."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from orchestrator.cli import main
from orchestrator.exo.sweep import load_sweep_spec, plan_runs, read_sweep_csv, run_sweep

from .conftest import write_base

pytestmark = pytest.mark.slow

STEP_WALL = 0.005
"""Wall time each FMU step sleeps [s]: a 0.3 s run takes >= 1.5 s, long enough to be hit."""


def _kill_spec(directory: Path, marker: Path) -> Path:
    """Four runs of SweepJoint in the workers' own processes (isolate = false); the first
    run to start writes its process id (the worker's) into ``marker``."""
    path = directory / "spec.toml"
    path.write_text(f"""base = "base.toml"
[set]
"plant.isolate" = false
"plant.parameters.step_wall_s" = {STEP_WALL!r}
"plant.parameters.mark_file" = "{marker}"
[grid]
"controller.type" = ["pid", "tde-ipid"]
"plant.parameters.mgl" = [1.0, 2.0]
""")
    return path


class _Killer(threading.Thread):
    """Sends SIGKILL to the process whose id appears in ``marker`` (once it appears)."""

    def __init__(self, marker: Path, timeout: float = 300.0) -> None:
        super().__init__(daemon=True)
        self.marker, self.timeout = marker, timeout
        self.killed: int | None = None

    def run(self) -> None:
        t_end = time.monotonic() + self.timeout
        while time.monotonic() < t_end:
            try:
                pid = int(self.marker.read_text())
            except (OSError, ValueError):
                time.sleep(0.02)
                continue
            time.sleep(0.2)  # well inside the run (>= 1.5 s)
            os.kill(pid, signal.SIGKILL)
            self.killed = pid
            return


def _sweep_with_a_kill(tmp_path: Path, fmu: Path, *cluster: str) -> tuple[Path, dict[str, str]]:
    """``exocosim sweep`` of :func:`_kill_spec` with the worker of the first run killed
    mid-run; asserts exit 0, every row completed and exactly the killed run with 2
    attempts; returns the results directory and that run's row."""
    write_base(tmp_path, fmu)
    marker = tmp_path / "running.pid"
    spec = _kill_spec(tmp_path, marker)
    out = tmp_path / "out"
    killer = _Killer(marker)
    killer.start()
    assert main(["sweep", str(spec), "--out", str(out), *cluster, "--no-plots"]) == 0
    killer.join(1.0)
    assert killer.killed is not None and killer.killed != os.getpid()
    rows = read_sweep_csv(out / "sweep.csv")
    assert [r["status"] for r in rows] == ["completed"] * 4, rows
    assert sorted(r["attempts"] for r in rows) == ["1", "1", "1", "2"]
    return out, next(r for r in rows if r["attempts"] == "2")


def test_a_worker_killed_mid_run_costs_no_run(sweep_fmu, tmp_path):
    """SIGKILL to a local-cluster worker while it runs a walk: the sweep exits 0, every row
    is completed, the run that was hit has attempts = 2 (retried with its FMU isolated) and
    its metrics equal the same run alone."""
    out, hit = _sweep_with_a_kill(tmp_path, sweep_fmu, "--workers", "2")
    alone = tmp_path / "alone"
    assert main(["run", "--config", str(out / "runs" / hit["run_id"] / "run.toml"),
                 "--out", str(alone), "--no-figures"]) == 0
    summary = json.loads((alone / "summary.json").read_text())
    assert hit["rms_error_rad[1]"] == repr(summary["rms_error_rad"][0])


def test_a_run_that_segfaults_every_try_is_crashed_after_the_retries(sweep_fmu, tmp_path,
                                                                   client):
    """A crash FMU that kills its process with SIGSEGV on every run: that run is 'crashed'
    with attempts = retries + 1 and the signal in its error; the other run completes; of
    the two workers exactly one was lost (the first try, in its process; the retries ran
    the FMU in child processes)."""
    write_base(tmp_path, sweep_fmu)
    path = tmp_path / "spec.toml"
    path.write_text("""base = "base.toml"
[set]
"plant.isolate" = false
[grid]
"plant.parameters.segfault_at" = [-1.0, 0.05]
""")
    spec = load_sweep_spec(path)
    before = set(client.run(os.getpid).values())
    outcome = run_sweep(client, plan_runs(spec), tmp_path / "out", spec.varied, retries=2)
    ok, bad = sorted(outcome.rows, key=lambda r: r["values"]["plant.parameters.segfault_at"])
    assert ok["status"] == "completed" and ok["attempts"] == 1
    assert bad["status"] == "crashed" and bad["attempts"] == 3
    assert "SIGSEGV" in bad["error"], bad["error"]
    client.wait_for_workers(2, timeout=60)
    after = set(client.run(os.getpid).values())
    assert len(before) == len(after) == 2 and len(before - after) == 1
    rows = {r["run_id"]: r for r in read_sweep_csv(tmp_path / "out" / "sweep.csv")}
    assert rows[bad["run_id"]]["attempts"] == "3"


def test_resume_keeps_crashed_runs_unless_asked_to_retry_them(sweep_fmu, tmp_path):
    """--resume keeps a run stored as crashed (no run started); --resume --retry-failed
    runs it again (with --retries 0: one more try, crashed again, attempts = 1)."""
    write_base(tmp_path, sweep_fmu)
    spec = tmp_path / "spec.toml"
    spec.write_text("""base = "base.toml"
[set]
"plant.isolate" = false
"plant.parameters.segfault_at" = 0.05
[grid]
"controller.type" = ["pid"]
""")
    out = tmp_path / "out"
    args = ["sweep", str(spec), "--out", str(out), "--workers", "1", "--no-plots"]
    assert main([*args, "--retries", "1"]) == 1
    (row,) = read_sweep_csv(out / "sweep.csv")
    assert row["status"] == "crashed" and row["attempts"] == "2"
    stamp = (out / "runs" / row["run_id"] / "row.json").stat().st_mtime_ns
    assert main([*args, "--resume"]) == 1
    assert (out / "runs" / row["run_id"] / "row.json").stat().st_mtime_ns == stamp
    assert main([*args, "--resume", "--retry-failed", "--retries", "0"]) == 1
    (again,) = read_sweep_csv(out / "sweep.csv")
    assert again["status"] == "crashed" and again["attempts"] == "1"
    assert (out / "runs" / row["run_id"] / "row.json").stat().st_mtime_ns != stamp


@pytest.fixture
def external_cluster(tmp_path: Path) -> Iterator[str]:
    """A ``dask scheduler`` and two ``dask worker`` processes (1 thread each, with their
    nannies), started from the command line as on a cluster; yields the address."""
    sched_file = tmp_path / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0"}
    dask = [sys.executable, "-m", "distributed.cli.dask_scheduler"]
    procs = [subprocess.Popen([*dask, "--scheduler-file", str(sched_file), "--port", "0",
                               "--dashboard-address", ":0"], env=env,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              start_new_session=True)]
    try:
        t_end = time.monotonic() + 60
        while not sched_file.exists() and time.monotonic() < t_end:
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        for _ in range(2):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "distributed.cli.dask_worker", address,
                 "--nthreads", "1", "--nworkers", "1", "--dashboard-address", ":0"],
                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                start_new_session=True))
        from distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def test_a_worker_killed_on_an_external_scheduler_costs_no_run(sweep_fmu, tmp_path,
                                                              external_cluster):
    """The kill test against a separately started scheduler and two workers (allowed
    failures 0, as docs/sweeps.md advises), through --scheduler: the sweep exits 0 and
    every row is completed, the run that was hit with attempts = 2."""
    _sweep_with_a_kill(tmp_path, sweep_fmu, "--scheduler", external_cluster)


def _square_or_die_once(x: float, flag: str) -> float:
    """``x²``; the first call to remove ``flag`` ends its process instead (a worker lost)."""
    try:
        os.remove(flag)
    except FileNotFoundError:
        return x * x
    os._exit(3)


def test_dask_map_resubmits_a_chunk_whose_worker_died(tmp_path, client):
    """DaskMap (optimize-gait's map over Dask workers) runs a chunk again when its worker
    died, so the map equals the serial map; with retries = 0 the loss is raised."""
    import functools

    from distributed import KilledWorker

    from orchestrator.cosim.sweep.dask_map import DaskMap

    flag = tmp_path / "die.flag"
    flag.write_text("once")
    func = functools.partial(_square_or_die_once, flag=str(flag))
    dm = DaskMap(client, chunked=False)
    xs = [0.5 * k for k in range(6)]
    assert dm(func, xs) == [x * x for x in xs]
    assert dm.resubmitted == 1 and not flag.exists()
    flag.write_text("once")
    client.wait_for_workers(2, timeout=60)
    with pytest.raises(KilledWorker):
        DaskMap(client, chunked=False, retries=0)(func, xs)

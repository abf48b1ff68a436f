"""FMUs that kill or hang their process, run isolated (issue 16), through the real CLI.

``CrashAt.fmu`` (``fmus/crash_at.c``, compiled with gcc for the session) segfaults, calls
``_exit(3)``, loops forever or allocates without bound in ``fmi2DoStep`` from t = 0.3 s. As a
foreign FMU it runs in a child process by default. Each fault must end the run with status
``error``, one stderr line naming the component, the FMI call and the time, every row up to
t = 0.3 s (a byte-identical prefix of the fault-free run), exit status 1, within
``step_timeout`` plus the tool's start-up, and leave no process behind.
"""

from __future__ import annotations

import time
from pathlib import Path

import psutil
import pytest

from tests.orchestrator.conftest import write_two_joint_scenario
from tests.same_text import assert_same_text, assert_text_prefix

from .conftest import CliRun, assert_one_line_failure, run_cli

STEP_TIMEOUT = 3.0  # [s]
START_UP = 15.0  # [s] generous bound of interpreter start, imports, extraction on 2 busy cores


def children_of(pid: int) -> list[psutil.Process]:
    """The live descendants of ``pid``."""
    try:
        return psutil.Process(pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return []


def _gone(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


def _crash_run(work: Path, fmu: Path, fault: str | None, *, plant: str = "",
               step_timeout: float = STEP_TIMEOUT, options: tuple[str, ...] = ()
               ) -> tuple[CliRun, Path, float]:
    work.mkdir(parents=True, exist_ok=True)
    marker = work / "marker.txt"
    params = f'marker = "{marker}"' + (f", {fault} = 0.3" if fault else "")
    toml = write_two_joint_scenario(
        work, fmu, extra=f"parameters = {{ {params} }}\n{plant}",
        master=f"step = 0.001\nstop_time = 1.0\nstep_timeout = {step_timeout}")
    t0 = time.monotonic()
    run = run_cli(["run", "--config", str(toml), *options], work, timeout=120)
    return run, marker, time.monotonic() - t0


def _child_pid(marker: Path) -> int:
    first = marker.read_text().splitlines()[0]
    assert first.startswith("initialized pid "), first
    return int(first.split()[-1])


@pytest.fixture(scope="module")
def fault_free(crash_at_fmu, tmp_path_factory) -> CliRun:
    """CrashAt without a fault, isolated (1 s, 1001 rows)."""
    run, _, _ = _crash_run(tmp_path_factory.mktemp("crash_free"), crash_at_fmu, None)
    assert run.returncode == 0, run.stderr
    return run


@pytest.mark.parametrize("fault, plant, cause", [
    ("segfault_at", "", "the FMU's process was killed by SIGSEGV"),
    ("exit_at", "", "the FMU's process exited with status 3"),
    ("hang_at", "", (f"no answer within step_timeout = {STEP_TIMEOUT:g} s; the FMU's "
                     "process was killed")),
    ("alloc_at", "memory_limit_mb = 512", ("the FMU's process was killed by SIGABRT (with "
                                           "memory_limit_mb = 512: an allocation may have "
                                           "failed)")),
], ids=["segfault", "_exit", "endless-loop", "unbounded-allocation"])
def test_a_dying_or_hung_fmu_ends_the_run_with_partial_results(
        crash_at_fmu, fault_free, tmp_path, fault, plant, cause):
    """Exit 1 within step_timeout + start-up, one line 'plant: fmi2DoStep at t = 0.300000 s:
    <cause>', status error, rows to t = 0.3 s identical to the fault-free run's, the child
    process gone, no extraction directory left."""
    run, marker, took = _crash_run(tmp_path, crash_at_fmu, fault, plant=plant)
    err = assert_one_line_failure(run)
    assert err == f"exocosim run: error: plant: fmi2DoStep at t = 0.300000 s: {cause}"
    s = run.summary
    assert s["status"] == "error" and s["reason"] == err.split("error: ", 1)[1]
    rec = run.records
    assert rec["time"][-1] == 0.3 and len(rec) == 301
    full = (fault_free.out / "results.csv").read_text().splitlines()
    part = (run.out / "results.csv").read_text().splitlines()
    assert_text_prefix(part, full, "the failed run's results.csv")
    assert took < STEP_TIMEOUT + START_UP, took
    pid = _child_pid(marker)
    assert _gone(pid), psutil.Process(pid)
    assert marker.read_text().splitlines()[-1].startswith(fault.split("_")[0])


def test_cpu_limit_kills_an_endless_loop(crash_at_fmu, tmp_path):
    """cpu_limit_s = 3 and no step timeout: the endless loop is ended by SIGXCPU; the line
    says which limit."""
    run, marker, _ = _crash_run(tmp_path, crash_at_fmu, "hang_at", plant="cpu_limit_s = 3",
                                step_timeout=0)
    err = assert_one_line_failure(run)
    assert "plant: fmi2DoStep at t = 0.300000 s: the FMU's process was killed by SIGXCPU: " \
           "CPU-time limit cpu_limit_s = 3 s reached" in err
    assert run.summary["status"] == "error" and len(run.records) == 301
    assert _gone(_child_pid(marker))


def test_no_isolate_runs_the_fmu_in_process(crash_at_fmu, tmp_path):
    """--no-isolate: the FMU runs in the tool's process (no child), so its _exit(3) ends the
    tool itself: exit status 3 and no summary (what isolation prevents)."""
    run, marker, _ = _crash_run(tmp_path, crash_at_fmu, "exit_at", options=("--no-isolate",))
    assert run.returncode == 3
    assert not (run.out / "summary.json").exists()
    assert marker.read_text().splitlines()[-1] == "exit 0.300000"


def test_isolated_walk_equals_in_process_walk(tmp_path):
    """The exoskeleton walk (1 s, default scenario) gives a byte-identical results.csv
    isolated and in process."""
    runs = {}
    for flag in ("--isolate", "--no-isolate"):
        work = tmp_path / flag.strip("-")
        work.mkdir()
        runs[flag] = run_cli(["run", "--stop", "1.0", "--no-figures", flag], work, timeout=300)
        assert runs[flag].returncode == 0, runs[flag].stderr
    a = (runs["--isolate"].out / "results.csv").read_bytes()
    b = (runs["--no-isolate"].out / "results.csv").read_bytes()
    assert len(a) > 100_000
    assert_same_text(a, b, "results.csv isolated and in process")


def test_a_child_killed_from_outside_ends_the_run_at_once(crash_at_fmu, tmp_path):
    """SIGKILL to the FMU's process while it hangs (what the OOM killer does), with a 60 s
    step timeout: the run ends within seconds, not at the timeout, saying who did not
    kill it."""
    import json
    import os
    import signal
    import subprocess
    import sys

    from .conftest import cli_env

    marker = tmp_path / "marker.txt"
    toml = write_two_joint_scenario(
        tmp_path, crash_at_fmu, extra=f'parameters = {{ marker = "{marker}", hang_at = 0.3 }}',
        master="step = 0.001\nstop_time = 1.0\nstep_timeout = 60")
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(tmp_path / "out")], cwd=tmp_path,
                            env=cli_env(tmp_path / "tmp"), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while not (marker.exists() and "hang" in marker.read_text()):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    t0 = time.monotonic()
    os.kill(_child_pid(marker), signal.SIGKILL)
    _, err = proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 10.0
    assert proc.returncode == 1
    assert err.strip() == ("exocosim run: error: plant: fmi2DoStep at t = 0.300000 s: the "
                           "FMU's process was killed by SIGKILL (not by exocosim: the "
                           "kernel's OOM killer or another process)")
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["status"] == "error" and s["n_comm_steps"] == 300


def test_killing_the_tool_kills_the_fmu_process(crash_at_fmu, tmp_path):
    """SIGKILL to exocosim itself while the isolated FMU hangs: the child (asked for
    PR_SET_PDEATHSIG) is gone within 10 s, no orphan keeps looping."""
    import os
    import signal
    import subprocess
    import sys

    from .conftest import cli_env

    marker = tmp_path / "marker.txt"
    toml = write_two_joint_scenario(
        tmp_path, crash_at_fmu, extra=f'parameters = {{ marker = "{marker}", hang_at = 0.3 }}',
        master="step = 0.001\nstop_time = 1.0\nstep_timeout = 60")
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(tmp_path / "out")], cwd=tmp_path,
                            env=cli_env(tmp_path / "tmp"), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60.0
    while not (marker.exists() and "hang" in marker.read_text()):
        assert proc.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    child = _child_pid(marker)
    assert not _gone(child)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    deadline = time.monotonic() + 10.0
    while not _gone(child):
        assert time.monotonic() < deadline, "the FMU's process outlived the tool"
        time.sleep(0.05)

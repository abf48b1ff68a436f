"""Ctrl-C while an FMU hangs inside doStep (Faulty.fmu with ``hang_at``), in process and
isolated. The first SIGINT is deferred to the next tick, which never comes; 2 s later
(``ESCALATE_AFTER``) the tool repeats it to itself, which ends the wait, so ONE Ctrl-C ends
the run as ``interrupted`` with the rows so far, exit 130, one line."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from orchestrator.cosim.interrupt import ESCALATE_AFTER
from orchestrator.cosim.recording import read_csv
from tests.orchestrator.conftest import write_two_joint_scenario

from .conftest import cli_env
from .test_isolation import children_of


def _start_hung_run(faulty_fmu: Path, tmp_path: Path, *options: str
                    ) -> tuple[subprocess.Popen[str], Path]:
    marker = tmp_path / "marker.txt"
    toml = write_two_joint_scenario(
        tmp_path, faulty_fmu, extra=f'parameters = {{ hang_at = 0.3, marker = "{marker}" }}')
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(tmp_path / "out"), *options],
                            cwd=tmp_path, env=cli_env(tmp_path / "tmp"),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while not (marker.exists() and "hang" in marker.read_text()):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    return proc, marker


def _assert_interrupted(proc: subprocess.Popen[str], tmp_path: Path, err: str) -> dict:
    assert proc.returncode == 130, err
    assert err.strip() == "exocosim: interrupted"
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["status"] == "interrupted" and "SIGINT" in s["reason"]
    rec = read_csv(tmp_path / "out" / "results.csv")
    assert rec["time"][-1] == 0.3 and len(rec) == 301
    assert list((tmp_path / "tmp").glob("exocosim-fmu-*")) == []
    return s


def test_second_sigint_ends_a_hung_fmu_as_interrupted(faulty_fmu, tmp_path):
    """In process: hang at t = 0.3 s, SIGINT, 1 s later SIGINT again: exit 130, status
    interrupted, reason names the FMU failure, 301 rows, the FMU's own code saw the
    interrupt."""
    proc, marker = _start_hung_run(faulty_fmu, tmp_path, "--no-isolate")
    proc.send_signal(signal.SIGINT)
    time.sleep(1.0)
    assert proc.poll() is None  # deferred: the master waits for the step to return
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    s = _assert_interrupted(proc, tmp_path, err)
    assert "fmi2Fatal" in s["reason"]
    assert marker.read_text().splitlines()[-1] == "hang interrupted"


@pytest.mark.parametrize("isolate", ["--no-isolate", "--isolate"])
def test_one_sigint_ends_a_hung_fmu(faulty_fmu, tmp_path, isolate):
    """One SIGINT during the hang: exit 130 within ESCALATE_AFTER + 10 s, status
    interrupted, 301 rows, no FMU process left (isolated: the child was killed)."""
    proc, marker = _start_hung_run(faulty_fmu, tmp_path, isolate)
    kids = children_of(proc.pid)
    assert len(kids) == (1 if isolate == "--isolate" else 0), kids
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    took = time.monotonic() - t0
    assert took < ESCALATE_AFTER + 10.0, took
    s = _assert_interrupted(proc, tmp_path, err)
    assert not any(k.is_running() and k.status() != "zombie" for k in kids)
    if isolate == "--no-isolate":  # the repeated signal reached the FMU's Python
        assert "fmi2Fatal" in s["reason"]
        assert marker.read_text().splitlines()[-1] == "hang interrupted"

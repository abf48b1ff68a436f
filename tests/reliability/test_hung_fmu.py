"""Ctrl-C while an FMU hangs inside doStep (Faulty.fmu with ``hang_at``): the first SIGINT is
deferred to the next tick, which never comes; the second one interrupts the FMU's Python
(pythonfmu reports fmi2Fatal) and the run still ends as ``interrupted`` with the rows so
far, exit 130, one line."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

from orchestrator.cosim.recording import read_csv
from tests.orchestrator.conftest import write_two_joint_scenario

from .conftest import cli_env


def test_second_sigint_ends_a_hung_fmu_as_interrupted(faulty_fmu, tmp_path):
    """Hang at t = 0.3 s, SIGINT, 1 s later SIGINT again: exit 130, status interrupted,
    reason names the FMU failure, 301 rows, the FMU's own code saw the interrupt."""
    marker = tmp_path / "marker.txt"
    toml = write_two_joint_scenario(
        tmp_path, faulty_fmu, extra=f'parameters = {{ hang_at = 0.3, marker = "{marker}" }}')
    out, tmp = tmp_path / "out", tmp_path / "tmp"
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(out)], cwd=tmp_path, env=cli_env(tmp),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60.0
    while not (marker.exists() and "hang" in marker.read_text()):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    time.sleep(1.0)
    assert proc.poll() is None  # deferred: the master waits for the step to return
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert err.strip() == "exocosim: interrupted"
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted"
    assert "SIGINT" in s["reason"] and "fmi2Fatal" in s["reason"]
    rec = read_csv(out / "results.csv")
    assert rec["time"][-1] == 0.3 and len(rec) == 301
    assert marker.read_text().splitlines()[-1] == "hang interrupted"
    assert list(tmp.glob("exocosim-fmu-*")) == []

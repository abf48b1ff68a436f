"""SIGINT / SIGTERM in the middle of an exoskeleton run (real ExoPlant.fmu, CLI subprocess):
exit 130, ``status = interrupted``, the rows so far on the exact grid, the FMU freed."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from orchestrator.cosim.recording import read_csv

from .conftest import cli_env


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_mid_run_keeps_partial_results(plant_fmu_path, tmp_path, sig):
    """A signal 3 s after the FMU is extracted, in a 600 s fixed-base run: exit 130, one line,
    status interrupted, rows t_k = k·h up to the interruption, summary time = last row, no FMU
    directory left. (600 s, not 60: on a fast CPU the held pelvis runs 60 s in under 3 s.)"""
    out, tmp = tmp_path / "out", tmp_path / "tmp"
    toml = tmp_path / "exo.toml"
    toml.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nbase = "fixed"\n'
                    "[master]\nstop_time = 600.0\n[output]\nfigures = false\n")
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(out)], cwd=tmp_path, env=cli_env(tmp),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120.0
    while not list(tmp.glob("exocosim-fmu-*")) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()[1]
        time.sleep(0.05)
    time.sleep(3.0)  # the FMU is loaded: set-up takes ~1 s, then the 600 s loop
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and err.strip() == "exocosim: interrupted"
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted" and f"interrupted by {sig.name}" in s["reason"]
    rec = read_csv(out / "results.csv")
    k = np.arange(len(rec))
    assert 1 <= len(rec) < 600_001
    np.testing.assert_array_equal(rec["time"], k * 1e-3)  # [s] exact grid, no gap
    assert s["sim_time_s"] == rec["time"][-1]
    assert list(tmp.glob("exocosim-fmu-*")) == []  # freed


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_while_writing_keeps_complete_files(plant_fmu_path, tmp_path, sig):
    """A signal while results.csv of a completed 20 s run is being written: the writing
    finishes (all 20 001 rows, summary completed, no .part file left), then exit 130."""
    out, tmp = tmp_path / "out", tmp_path / "tmp"
    toml = tmp_path / "exo.toml"
    toml.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nbase = "fixed"\n'
                    "[master]\nstop_time = 20.0\n[output]\nfigures = false\n")
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--out", str(out)], cwd=tmp_path, env=cli_env(tmp),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    part = out / "results.csv.part"
    deadline = time.monotonic() + 300.0
    while not part.exists():
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.002)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.strip() == "exocosim: interrupted"
    assert not part.exists()
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed"
    rec = read_csv(out / "results.csv")
    np.testing.assert_array_equal(rec["time"], np.arange(20_001) * 1e-3)


def test_sigterm_mid_simulate_keeps_partial_results(plant_fmu_path, tmp_path):
    """SIGTERM 2 s into a 600 s ``exocosim simulate ExoPlant.fmu``: exit 130, status
    interrupted, rows on the exact grid up to the signal, FMU freed."""
    out, tmp = tmp_path / "out", tmp_path / "tmp"
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "simulate",
                             str(plant_fmu_path), "--stop", "600", "--step", "0.001",
                             "--record", "q[*]", "--out", str(out)], cwd=tmp_path,
                            env=cli_env(tmp), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 120.0
    while not list(tmp.glob("exocosim-fmu-*")) and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()[1]
        time.sleep(0.05)
    time.sleep(2.0)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.strip() == "exocosim: interrupted"
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted" and "SIGTERM" in s["reason"]
    rec = read_csv(out / "results.csv")
    assert 1 < len(rec) < 600_001
    np.testing.assert_array_equal(rec["time"], np.arange(len(rec)) * 1e-3)
    assert list(tmp.glob("exocosim-fmu-*")) == []

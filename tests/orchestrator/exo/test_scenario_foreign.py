"""Scenarios on a foreign joint-torque FMU (two pendulums built in the tests) from a CSV."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.cosim.recording import read_csv
from tests.orchestrator.conftest import write_two_joint_scenario
from tests.same_text import assert_same_text

SUMMARY_KEYS = ("status", "controller", "terrain", "base", "comm_step_s", "n_comm_steps",
                "sim_time_s", "wall_time_s", "real_time_factor", "steps_completed",
                "stairs_climbed", "fallen", "fall_time_s", "rms_error_rad", "max_error_rad",
                "rms_torque_Nm", "peak_torque_Nm", "cop_in_support_fraction",
                "min_cop_margin_m")


@pytest.mark.parametrize("kind", ["pid", "tde-ipid", "tde-ipidesmc"])
def test_all_controllers_drive_a_foreign_fmu(test_fmus, tmp_path, kind):
    """Each controller tracks the analytic CSV reference on a foreign FMU; summary complete."""
    toml = write_two_joint_scenario(tmp_path, test_fmus["TwoJoint"])
    out = tmp_path / "out"
    assert main(["run", "--config", str(toml), "--controller", kind, "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert set(SUMMARY_KEYS) <= set(s)
    assert s["status"] == "completed" and s["controller"] == kind
    assert s["n_comm_steps"] == 2000 and s["sim_time_s"] == pytest.approx(2.0)
    assert s["terrain"] is None and s["base"] is None and s["steps_completed"] is None
    assert len(s["rms_error_rad"]) == 2 and len(s["peak_torque_Nm"]) == 2
    assert max(s["rms_error_rad"]) < 0.005  # [rad]
    rec = read_csv(out / "results.csv")
    t = rec["time"]
    np.testing.assert_allclose(rec["reference.q_ref[1]"], 0.3 * np.sin(np.pi * t), atol=1e-6)
    # derivatives come from a spline of the positions (the CSV has none)
    np.testing.assert_allclose(rec["reference.dq_ref[1]"], 0.3 * np.pi * np.cos(np.pi * t),
                               atol=2e-3)
    err = rec["reference.q_ref[2]"] - rec["plant.q[2]"]
    assert np.sqrt(np.mean(err ** 2)) == pytest.approx(s["rms_error_rad"][1], rel=1e-9)


def test_same_configuration_twice_gives_identical_csv(test_fmus, tmp_path):
    """Two runs of one configuration write byte-identical results.csv (noise seeded)."""
    toml = write_two_joint_scenario(tmp_path, test_fmus["TwoJoint"],
                                    master="step = 0.002\nstop_time = 1.0")
    text = toml.read_text() + "\n[disturbance]\nnoise_q = 1e-4\nnoise_ddq = 0.05\nseed = 7\n"
    toml.write_text(text)
    outs = []
    for name in ("a", "b"):
        assert main(["run", "--config", str(toml), "--out", str(tmp_path / name)]) == 0
        outs.append((tmp_path / name / "results.csv").read_bytes())
    assert_same_text(outs[0], outs[1], "results.csv of the two runs")
    rec = read_csv(tmp_path / "a" / "results.csv")
    noise = rec["sensor.m_q[1]"] - rec["plant.q[1]"]
    assert 0.5e-4 < np.std(noise) < 2e-4  # the noise really is there, seeded


def _bad(tmp_path, test_fmus, capsys, argv, *, extra="", master="step = 0.001",
         edit=None):
    toml = write_two_joint_scenario(tmp_path, test_fmus["TwoJoint"], extra=extra,
                                    master=master)
    if edit is not None:
        toml.write_text(edit(toml.read_text()))
    status = main(["run", "--config", str(toml), "--out", str(tmp_path / "out")] + argv)
    err = capsys.readouterr().err
    assert status not in (0, None)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    return err


@pytest.mark.parametrize("case, needle", [
    ("unknown_key", "master.stepp: unknown key"),
    ("unknown_section", "plantt: unknown section"),
    ("malformed", "malformed TOML"),
    ("unknown_controller", "controller.type"),
    ("zero_step", "master.step: must be > 0"),
    ("negative_step_cli", "master.step: must be > 0"),
    ("missing_variable", "has no variable 'T[1]'"),
    ("not_an_fmu", "not a zip archive"),
    ("bad_gain", "controller.Kp"),
])
def test_bad_input_is_one_line_error(test_fmus, tmp_path, capsys, case, needle):
    """Each bad input ends with exit status 1 and one line naming the problem (and file)."""
    argv: list[str] = []
    kw: dict = {}
    if case == "unknown_key":
        kw["master"] = "stepp = 0.001"
    elif case == "unknown_section":
        kw["edit"] = lambda s: s + "\n[plantt]\nx = 1\n"
    elif case == "malformed":
        kw["edit"] = lambda s: s + "\n[master\n"
    elif case == "unknown_controller":
        kw["edit"] = lambda s: s.replace('type = "tde-ipidesmc"', 'type = "lqr"')
    elif case == "zero_step":
        kw["master"] = "step = 0.0"
    elif case == "negative_step_cli":
        argv = ["--step", "-0.001"]
    elif case == "missing_variable":
        kw["extra"] = 'torque = "T[{i}]"'
    elif case == "not_an_fmu":
        kw["edit"] = lambda s: s.replace(str(test_fmus["TwoJoint"]), "ref.csv")
    elif case == "bad_gain":
        kw["edit"] = lambda s: s.replace("[master]", "Kp = [1.0]\n[master]")
    err = _bad(tmp_path, test_fmus, capsys, argv, **kw)
    assert needle in err
    if case in ("unknown_key", "unknown_section", "malformed", "unknown_controller",
                "zero_step"):
        assert "two.toml" in err  # names the file


def test_missing_config_file_is_one_line_error(tmp_path, capsys):
    """A scenario file that does not exist: exit 1, one line naming it."""
    assert main(["run", "--config", str(tmp_path / "nope.toml")]) == 1
    err = capsys.readouterr().err
    assert "nope.toml" in err and "does not exist" in err and len(err.splitlines()) == 1


def test_fmu_failing_mid_run_writes_partial_results(test_fmus, tmp_path, capsys):
    """An FMU failing at t = 0.5 s: exit 1, one line, results up to 0.5 s, status error."""
    err = _bad(tmp_path, test_fmus, capsys, [], extra="parameters = { fail_at = 0.5 }")
    assert "plant: fmi2DoStep returned" in err and "t = 0.500000 s" in err
    s = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert s["status"] == "error" and "fmi2DoStep" in s["reason"]
    rec = read_csv(tmp_path / "out" / "results.csv")
    assert rec["time"][-1] == 0.5 and len(rec) == 501


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_interrupts_with_partial_results(test_fmus, tmp_path, sig):
    """Ctrl-C (or SIGTERM) mid-run: exit 130, status interrupted, rows so far written."""
    toml = write_two_joint_scenario(tmp_path, test_fmus["TwoJoint"],
                                    master="step = 0.001\nstop_time = 600.0")
    out = tmp_path / "out"
    private_tmp = tmp_path / "tmp"  # the FMU is extracted here once the run is being set up
    private_tmp.mkdir()
    proc = subprocess.Popen([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                             str(toml), "--controller", "pid", "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "TMPDIR": str(private_tmp)})
    deadline = time.monotonic() + 60.0
    # a foreign FMU runs isolated: wait until its child process has extracted it too
    while not list(private_tmp.glob("exocosim-fmu-*/work/exocosim-fmu-*")) \
            and time.monotonic() < deadline:
        assert proc.poll() is None, proc.communicate()[1]
        time.sleep(0.05)
    time.sleep(1.5)  # well inside the 600 s loop
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "interrupted"
    rec = read_csv(out / "results.csv")
    assert 1 < len(rec) < 600_001 and rec["time"][-1] < 600.0

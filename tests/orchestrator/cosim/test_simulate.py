"""``exocosim simulate`` and :func:`simulate_single_fmu` against analytic values and fmpy."""

from __future__ import annotations

import json

import fmpy
import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.cosim.recording import read_csv
from orchestrator.cosim.single_fmu import simulate_single_fmu


def test_oscillator_without_inputs_matches_analytic_and_fmpy(test_fmus):
    """An FMU without inputs gives A·sin(ωt), A·cos(ωt) exactly as fmpy.simulate_fmu does."""
    start = {"amplitude": 2.0, "omega": 3.0}
    ours = simulate_single_fmu(test_fmus["Oscillator"], stop_time=2.0, step=0.01,
                               start_values=start).records
    ref = fmpy.simulate_fmu(str(test_fmus["Oscillator"]), stop_time=2.0, step_size=0.01,
                            output_interval=0.01, start_values=start)
    t = np.arange(201) * 0.01
    assert len(ours) == 201
    np.testing.assert_array_equal(ours["time"], t)
    np.testing.assert_allclose(ours["fmu.s"][1:], 2.0 * np.sin(3.0 * t[1:]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours["fmu.c"], 2.0 * np.cos(3.0 * t), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(ours["fmu.count"], np.arange(201))
    np.testing.assert_array_equal(ours["fmu.positive"], (ours["fmu.s"] > 0).astype(np.int8))
    # fmpy forms its communication points differently, so times differ in the last bits
    np.testing.assert_allclose(ref["time"], ours["time"], rtol=0, atol=1e-12)
    for name in ("s", "c"):
        np.testing.assert_allclose(ref[name], ours[f"fmu.{name}"], rtol=0, atol=1e-12)
    for name in ("count", "positive"):
        np.testing.assert_array_equal(np.asarray(ref[name], dtype=int), ours[f"fmu.{name}"])


def test_integrator_with_constant_input_matches_analytic_and_fmpy(test_fmus):
    """x' = u with constant u gives x0 + u·t, the same values as fmpy.simulate_fmu."""
    start = {"u": 0.5, "x0": -1.0}
    ours = simulate_single_fmu(test_fmus["Integrator"], stop_time=1.0, step=0.125,
                               start_values=start).records
    ref = fmpy.simulate_fmu(str(test_fmus["Integrator"]), stop_time=1.0, step_size=0.125,
                            output_interval=0.125, start_values=start)
    np.testing.assert_array_equal(ours["fmu.x"], -1.0 + 0.5 * np.arange(9) * 0.125)
    np.testing.assert_array_equal(ours["fmu.x"], ref["x"])


def test_cli_simulate_writes_csv_that_reads_back_exactly(test_fmus, tmp_path, capsys):
    """`exocosim simulate` exits 0 and its results.csv holds the exact doubles of the run."""
    out = tmp_path / "out"
    status = main(["simulate", str(test_fmus["Oscillator"]), "--stop", "1", "--step", "0.1",
                   "--start", "omega=1.5", "--out", str(out)])
    assert status == 0
    data = read_csv(out / "results.csv")
    direct = simulate_single_fmu(test_fmus["Oscillator"], stop_time=1.0, step=0.1,
                                 start_values={"omega": 1.5}).records
    assert data.dtype.names == ("time", "fmu.s", "fmu.c", "fmu.count", "fmu.positive")
    for name in data.dtype.names:
        np.testing.assert_array_equal(data[name], direct[name].astype(float))
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "completed" and summary["n_comm_steps"] == 10


def test_record_selects_variables(test_fmus):
    """--record keeps only the chosen outputs, in model order."""
    rec = simulate_single_fmu(test_fmus["Oscillator"], stop_time=0.1, step=0.05,
                              record=["c", "s"]).records
    assert rec.dtype.names == ("time", "fmu.s", "fmu.c")


@pytest.mark.parametrize("argv, needle", [
    (["--step", "0"], "step: must be > 0"),
    (["--step", "-0.1"], "step: must be > 0"),
    (["--start", "nope=1"], "nope"),
    (["--record", "nope"], "nope"),
])
def test_cli_simulate_bad_options_one_line_error(test_fmus, tmp_path, capsys, argv, needle):
    """Bad options end with exit status 1 and one line on stderr naming the problem."""
    status = main(["simulate", str(test_fmus["Gain"]), "--out", str(tmp_path)] + argv)
    err = capsys.readouterr().err
    assert status == 1
    assert needle in err and len(err.strip().splitlines()) == 1
    assert "Traceback" not in err


@pytest.mark.parametrize("command", ["simulate", "run"])
def test_help_lists_the_options(command, capsys):
    """`exocosim COMMAND --help` exits 0 and documents the issue's options."""
    with pytest.raises(SystemExit) as info:
        main([command, "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    wanted = {"simulate": ["--stop", "--step", "--start", "--out"],
              "run": ["--config", "--controller", "--terrain", "--base", "--steps", "--step",
                      "--animate", "--out"]}[command]
    for opt in wanted:
        assert opt in text


def test_fmu_is_extracted_privately_and_removed(test_fmus, tmp_path, monkeypatch):
    """The FMU is unpacked into a private (0700) temporary directory, removed afterwards,
    also when the run fails."""
    import os
    import stat
    import tempfile

    from orchestrator.cosim.fmu_component import FMUComponent

    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    comp = FMUComponent("x", test_fmus["Integrator"])
    mode = stat.S_IMODE(os.stat(comp._dir).st_mode)
    assert mode & 0o077 == 0 and os.path.isdir(comp._dir)
    comp.free()
    assert not os.path.exists(comp._dir)
    for start in ({"u": 1.0}, {"u": 1.0, "fail_at": 0.2}):
        res = simulate_single_fmu(test_fmus["Integrator"], stop_time=0.5, step=0.1,
                                  start_values=start)
        assert res.status == ("completed" if "fail_at" not in start else "error")
    assert not list(tmp_path.glob("exocosim-fmu-*"))

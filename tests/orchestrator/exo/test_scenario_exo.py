"""End-to-end scenarios on the exoskeleton FMU (real DART, real controllers, our master)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from confcheck import ConfigError
from controller.factory import make_config
from orchestrator.cli import main
from orchestrator.cosim.recording import read_csv, read_results
from orchestrator.exo.scenario import load_scenario, run_scenario
from plant_fmu.params import ExoParams
from tests.controller.unclipped import esmc_unclipped
from tests.same_text import assert_same_text


def _toml(tmp_path, fmu, body: str) -> str:
    path = tmp_path / "exo.toml"
    path.write_text(f'[plant]\nfmu = "{fmu}"\n{body}')
    return str(path)


def test_fixed_base_two_seconds_with_default_controller_completes(exo_fmu, tmp_path):
    """A 2 s fixed-base run with the default controller (tde-ipidesmc) completes and reports
    every summary key; balance metrics do not apply to a held pelvis. The recorded torque is
    the law's Eq. (38) command (recomputed from the recorded signals) clipped to the limits,
    and that command stays below a quarter of every limit. On ideal joints (the paper's
    setting), where the recorded angles are exact."""
    out = tmp_path / "out"
    cfg = _toml(tmp_path, exo_fmu, 'base = "fixed"\nactuators = "ideal"\n'
                                   '[master]\nstop_time = 2.0\n')
    assert main(["run", "--config", cfg, "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and s["controller"] == "tde-ipidesmc"
    assert s["base"] == "fixed" and s["terrain"] == "flat" and s["fallen"] is False
    assert s["n_comm_steps"] == 2000 and s["comm_step_s"] == 1e-3
    assert s["cop_in_support_fraction"] is None and s["min_cop_margin_m"] is None
    assert len(s["rms_error_rad"]) == 10 and len(s["peak_torque_Nm"]) == 10
    rec = read_csv(out / "results.csv")
    assert len(rec) == 2001 and rec["time"][-1] == 2.0
    tau_max = np.asarray(ExoParams().tau_max)
    u_unclipped, u = esmc_unclipped(rec, make_config("tde-ipidesmc", dt=1e-3), "reference")
    assert np.allclose(u, np.clip(u_unclipped, -tau_max, tau_max), rtol=0.0, atol=1e-9)
    # before the clip the held legs need at most 16 % of a limit (measured: 39 N·m, hip 7)
    assert np.max(np.abs(u_unclipped) / tau_max) < 0.25
    # the plant starts where the reference starts (q0 set from the plan)
    for i in range(1, 11):
        assert rec[f"plant.q[{i}]"][0] == pytest.approx(rec[f"reference.q_ref[{i}]"][0],
                                                        abs=1e-9)
    assert (out / "tracking.png").is_file() and (out / "torque.png").is_file()


def test_exo_run_twice_is_byte_identical(exo_fmu, tmp_path):
    """The same exoskeleton configuration run twice gives byte-identical results.csv."""
    cfg = _toml(tmp_path, exo_fmu, 'base = "fixed"\n[master]\nstop_time = 0.3\n'
                                   '[output]\nfigures = false\n')
    data = []
    for name in ("a", "b"):
        assert main(["run", "--config", cfg, "--out", str(tmp_path / name)]) == 0
        data.append((tmp_path / name / "results.csv").read_bytes())
    assert len(data[0]) > 10_000
    assert_same_text(data[0], data[1], "results.csv of the two runs")


def test_parquet_results_hold_the_csv_run_exactly(exo_fmu, tmp_path):
    """[output] format = "parquet" writes results.parquet (no results.csv) whose columns
    equal the CSV run's bit for bit; a format that does not exist is a ConfigError naming
    output.format."""
    body = 'base = "fixed"\n[master]\nstop_time = 0.3\n[output]\nfigures = false\n'
    runs = {}
    for fmt in ("csv", "parquet"):
        cfg = _toml(tmp_path, exo_fmu, body + f'format = "{fmt}"\n')
        assert main(["run", "--config", cfg, "--out", str(tmp_path / fmt)]) == 0
        runs[fmt] = read_results(tmp_path / fmt)
    assert not (tmp_path / "parquet" / "results.csv").exists()
    assert runs["csv"].dtype.names == runs["parquet"].dtype.names
    assert len(runs["csv"]) == 301
    for name in runs["csv"].dtype.names:
        a = np.asarray(runs["csv"][name], dtype=float)
        b = np.asarray(runs["parquet"][name], dtype=float)
        assert np.array_equal(a.view(np.int64), b.view(np.int64)), name
    with pytest.raises(ConfigError, match="output.format"):
        load_scenario(_toml(tmp_path, exo_fmu, '[output]\nformat = "hdf5"\n'))


def test_floating_base_without_torque_stops_fallen(exo_fmu, tmp_path, capsys):
    """With zero gains the floating exoskeleton falls: the run stops at the first tick the
    plant reports `fallen`, status fallen, exit 1, results up to that time written."""
    out = tmp_path / "out"
    cfg = _toml(tmp_path, exo_fmu, '[controller]\ntype = "pid"\nKp = 0.0\nKi = 0.0\n'
                                   'Kd = 0.0\n[master]\nstop_time = 4.0\n'
                                   '[output]\nfigures = false\n')
    assert main(["run", "--config", cfg, "--out", str(out)]) == 1
    assert "fallen" in capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "fallen" and s["fallen"] is True
    assert 0.0 < s["fall_time_s"] < 4.0
    rec = read_csv(out / "results.csv")
    assert rec["time"][-1] == s["fall_time_s"]
    assert rec["plant.fallen"][-1] == 1 and np.all(rec["plant.fallen"][:-1] == 0)
    assert np.all(rec["controller.u[1]"] == 0.0)


def test_default_scenario_is_floating_flat_esmc_planned_gait():
    """`exocosim run` without options: floating base, flat, tde-ipidesmc, planner, h = 1 ms."""
    sc = load_scenario(None)
    assert sc.plant.base == "floating" and sc.plant.terrain == "flat"
    assert sc.controller.type == "tde-ipidesmc" and sc.master.step == 1e-3
    assert sc.gait is not None and sc.reference is None and sc.gait.steps >= 10
    stairs = load_scenario(None, {"plant": {"terrain": "stairs"}, "gait": {"steps": 4}})
    assert stairs.gait.terrain == "stairs" and stairs.gait.steps == 4


def test_push_reaches_the_plant(exo_fmu, tmp_path):
    """A [disturbance] push is applied to F_ext only during its window."""
    cfg = _toml(tmp_path, exo_fmu, 'base = "fixed"\n[master]\nstop_time = 0.05\n'
                                   '[disturbance]\npush_force = 50.0\n'
                                   'push_direction = [1.0, 0.0, 0.0]\npush_time = 0.01\n'
                                   'push_duration = 0.02\n[output]\nfigures = false\n'
                                   'record = ["plant.F_ext[1]", "push.F[*]"]\n')
    sr = run_scenario(load_scenario(cfg))
    assert sr.result.status == "completed"
    rec = sr.result.records
    on = (rec["time"] >= 0.01 - 1e-12) & (rec["time"] < 0.03 - 1e-12)
    np.testing.assert_array_equal(rec["plant.F_ext[1]"], np.where(on, 50.0, 0.0))
    names = rec.dtype.names
    assert {"push.F[1]", "push.F[2]", "push.F[3]", "plant.F_ext[1]"} <= set(names)
    assert "plant.dq[1]" not in names  # what [output] record selects, + summary columns
    assert "plant.q[1]" in names and "controller.u[1]" in names


def test_missing_exo_fmu_is_built_then_reused(tmp_path, monkeypatch):
    """`exocosim run` builds dist/ExoPlant.fmu when it is missing and reuses it afterwards."""
    from orchestrator.exo.scenario import build
    target = tmp_path / "dist" / "ExoPlant.fmu"
    monkeypatch.setattr(build, "exo_fmu_path", lambda: target)
    path = build.ensure_exo_fmu()
    assert path == target and target.is_file()
    import fmpy
    assert fmpy.read_model_description(str(target)).coSimulation.modelIdentifier
    stamp = target.stat().st_mtime_ns
    assert build.ensure_exo_fmu() == target and target.stat().st_mtime_ns == stamp


def test_q0_perturbation_moves_the_plants_start_by_that_much(exo_fmu, tmp_path):
    """`[plant] q0_perturbation = d` starts every joint d [rad] from the walking reference's
    first sample (the plant's recorded q at t = 0 minus the reference's), on the floating
    base with the stabiliser, which otherwise sets q0 itself; 0 leaves them equal."""
    starts = {}
    for d in (0.0, 1e-9):
        out = tmp_path / f"o{d}"
        cfg = _toml(tmp_path, exo_fmu, f"q0_perturbation = {d!r}\n[master]\nstop_time = 0.01\n"
                                       "[output]\nfigures = false\n")
        assert main(["run", "--config", cfg, "--out", str(out)]) == 0
        rec = read_csv(out / "results.csv")
        # the exact angle: the default plant's encoders quantise the measured q
        starts[d] = np.array([rec[f"plant.q_true[{i}]"][0] - rec[f"reference.q_ref[{i}]"][0]
                              for i in range(1, 11)])
    assert np.all(starts[0.0] == 0.0)
    np.testing.assert_allclose(starts[1e-9], 1e-9, rtol=1e-6)


def test_q0_perturbation_out_of_range_is_a_config_error(tmp_path):
    """A perturbation above 0.1 rad is rejected naming the key."""
    cfg = tmp_path / "c.toml"
    cfg.write_text("[plant]\nq0_perturbation = 0.5\n")
    with pytest.raises(ConfigError, match=r"plant\.q0_perturbation"):
        load_scenario(cfg)

"""Faults during a run, through the real CLI in a subprocess: each ends with exit status 1,
one line on stderr, ``status`` and the reason in summary.json, the rows recorded so far in
results.csv, and every FMU freed (its private extraction directory removed).

FMUs: ``Faulty.fmu`` (two pendulums failing on purpose, ``fmus/Faulty.py``) under the
TDE-iPIDESMC controller with an analytic CSV reference, and the real ``ExoPlant.fmu`` under
``exocosim simulate``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tests.orchestrator.conftest import write_two_joint_scenario
from tests.same_text import assert_text_prefix

from .conftest import CliRun, assert_one_line_failure, run_cli

T_FAULT = 0.3  # [s]
SIGNS = (1, -1, 1, -1, 1, 1, -1, 1, -1, 1)  # torque pattern that drives joint 2 past 200 rad/s


def _faulty_run(work: Path, fmu: Path, parameter: str | None) -> tuple[CliRun, Path]:
    work.mkdir(parents=True, exist_ok=True)
    marker = work / "marker.txt"
    params = f'marker = "{marker}"' + (f", {parameter} = {T_FAULT}" if parameter else "")
    toml = write_two_joint_scenario(work, fmu, extra=f"parameters = {{ {params} }}",
                                    master="step = 0.001\nstop_time = 1.0")
    return run_cli(["run", "--config", str(toml)], work), marker


@pytest.fixture(scope="module")
def fault_free(faulty_fmu, tmp_path_factory) -> CliRun:
    """The same scenario without a fault (1 s, 1001 rows)."""
    run, _ = _faulty_run(tmp_path_factory.mktemp("fault_free"), faulty_fmu, None)
    assert run.returncode == 0, run.stderr
    return run


@pytest.mark.parametrize("parameter, needles, last_row, terminated", [
    # pythonfmu 0.7 turns any Python exception in do_step into fmi2Fatal (measured), after
    # which FMI 2.0 allows no call at all: not even fmi2Terminate or fmi2FreeInstance
    ("error_at", ["plant: fmi2DoStep returned fmi2Fatal at t = 0.300000 s",
                  "Faulty: fmi2Error on purpose"], 0.3, False),
    ("discard_at", ["plant: fmi2DoStep returned fmi2Discard at t = 0.300000 s"], 0.3, True),
    # NaN output at t = 0.301 s: the controller refuses it before the row is recorded
    ("nan_at", ["controller at t = 0.301000 s", "y[1] = nan is not finite"], 0.3, True),
    # finite but huge outputs: the control law overflows to a non-finite torque
    ("huge_at", ["controller at t = 0.301000 s", "torque u[1] = nan is not finite"], 0.3,
     True),
], ids=["fmi2Error", "fmi2Discard", "controller-raises", "non-finite-torque"])
def test_fault_stops_run_with_partial_results(faulty_fmu, fault_free, tmp_path, parameter,
                                              needles, last_row, terminated):
    """A fault at t = 0.3 s: exit 1, one line naming it, status error, rows up to the fault
    byte-identical to the fault-free run's, FMU terminated where FMI allows, and freed."""
    run, marker = _faulty_run(tmp_path, faulty_fmu, parameter)
    err = assert_one_line_failure(run)
    for needle in needles:
        assert needle in err
    s = run.summary
    assert s["status"] == "error"
    for needle in needles:
        assert needle in s["reason"]
    rec = run.records
    assert rec["time"][-1] == last_row and len(rec) == round(last_row / 1e-3) + 1
    full = (fault_free.out / "results.csv").read_text().splitlines()
    part = (run.out / "results.csv").read_text().splitlines()
    assert_text_prefix(part, full, "results.csv")  # header and every row so far: true ones
    assert s["sim_time_s"] == pytest.approx(last_row)
    calls = marker.read_text().splitlines()
    assert ("terminate" in calls) is terminated, calls


def test_nan_in_reference_csv_is_refused_before_the_run(faulty_fmu, tmp_path):
    """A NaN in the reference CSV: exit 1 before any step, one line naming the file."""
    toml = write_two_joint_scenario(tmp_path, faulty_fmu)
    ref = tmp_path / "ref.csv"
    lines = ref.read_text().splitlines()
    lines[50] = lines[50].rsplit(",", 1)[0] + ",nan"
    ref.write_text("\n".join(lines) + "\n")
    run = run_cli(["run", "--config", str(toml)], tmp_path)
    err = assert_one_line_failure(run)
    assert "ref.csv" in err and "non-finite" in err
    assert not (run.out / "results.csv").exists()  # nothing ran, nothing to keep


def _simulate_plant(work: Path, plant_fmu: Path, starts: list[str]) -> CliRun:
    return run_cli(["simulate", str(plant_fmu), "--stop", "0.1", "--step", "0.001",
                    "--start", *starts], work)


def test_plant_divergence_names_joint_and_time(plant_fmu_path, tmp_path):
    """ExoPlant with absurd but valid parameters (1 kg wearer, no armature, fixed base) and
    saturated torques diverges: exit 1, the reason names DART's divergence, joint and time;
    the rows before it are finite."""
    starts = ["base=fixed", "body_mass=1"] + [f"armature[{i}]=0" for i in range(1, 11)]
    starts += [f"tau[{i}]={s * 1e9:g}" for i, s in enumerate(SIGNS, start=1)]
    run = _simulate_plant(tmp_path, plant_fmu_path, starts)
    err = assert_one_line_failure(run)
    s = run.summary
    assert s["status"] == "error"
    for text in (err, s["reason"]):
        assert "fmi2DoStep returned fmi2Fatal at t = 0.005000 s" in text
        assert "DivergenceError" in text and "of joint 2" in text and "t = 0.006000 s" in text
    rec = run.records
    assert rec["time"][-1] == pytest.approx(0.005) and len(rec) == 6
    values = np.column_stack([rec[n] for n in rec.dtype.names])
    assert np.isfinite(values).all()


def test_non_finite_torque_input_is_refused_by_the_plant(plant_fmu_path, tmp_path):
    """A NaN torque given to ExoPlant: the first doStep fails naming tau[3]; row t = 0 kept."""
    run = _simulate_plant(tmp_path, plant_fmu_path, ["tau[3]=nan"])
    err = assert_one_line_failure(run)
    assert "tau[3] = nan at t = 0.000000 s is not finite" in err
    assert run.summary["status"] == "error" and "tau[3]" in run.summary["reason"]
    rec = run.records
    assert len(rec) == 1 and rec["time"][0] == 0.0


def test_fmi2error_from_a_c_fmu_frees_without_terminate(error_at_fmu, tmp_path):
    """A C FMU whose doStep returns fmi2Error at t = 0.3 s: exit 1, one line, status error,
    rows to 0.3 s; the master then calls fmi2FreeInstance but not fmi2Terminate (FMI 2.0:
    after fmi2Error only fmi2FreeInstance, fmi2Reset or fmi2SetFMUstate are allowed)."""
    run, marker = _faulty_run(tmp_path, error_at_fmu, "error_at")
    err = assert_one_line_failure(run)
    assert "plant: fmi2DoStep returned fmi2Error at t = 0.300000 s" in err
    s = run.summary
    assert s["status"] == "error" and "fmi2Error" in s["reason"]
    rec = run.records
    assert rec["time"][-1] == 0.3 and len(rec) == 301
    assert marker.read_text().splitlines() == ["initialized", "error 0.300000", "free"]


def test_invalid_plant_parameter_fails_initialisation_naming_it(plant_fmu_path, tmp_path):
    """body_mass = -1 passes to the FMU, which refuses it in fmi2ExitInitializationMode:
    exit 1, one line naming body_mass, status error, a header-only results.csv."""
    run = _simulate_plant(tmp_path, plant_fmu_path, ["body_mass=-1"])
    err = assert_one_line_failure(run)
    assert "fmi2ExitInitializationMode" in err and "body_mass = -1.0: must be > 0" in err
    assert run.summary["status"] == "error" and run.summary["n_comm_steps"] == 0
    assert (run.out / "results.csv").read_text().count("\n") == 1  # the header

"""What a plant is: ``[plant] model``, decided from the FMU's modelIdentifier when not given,
and threaded to the controller's default tuning (never the file name or the joint count)."""

from __future__ import annotations

import json
import math
import shutil

import numpy as np
import pytest

from confcheck import ConfigError
from controller.tuning import load_tuning
from orchestrator.cli import main
from orchestrator.exo.scenario import load_scenario
from orchestrator.exo.scenario.build import build_system
from orchestrator.exo.scenario.plant_section import EXO_MODEL_IDENTIFIER, model_of_fmu
from plant_fmu.params import ExoParams


def _ten_joint_scenario(directory, fmu, extra=""):
    t = (np.arange(51) * 0.01).tolist()
    header = "time," + ",".join(f"q[{i}]" for i in range(1, 11))
    rows = [f"{x!r}," + ",".join(repr(0.1 * math.sin(x)) for _ in range(10)) for x in t]
    (directory / "ref.csv").write_text("\n".join([header, *rows]) + "\n")
    toml = directory / "ten.toml"
    toml.write_text(f'[plant]\nfmu = "{fmu}"\n{extra}\n[reference]\ncsv = "ref.csv"\n'
                    '[master]\nstep = 0.001\nstop_time = 0.2\n[output]\nfigures = false\n')
    return toml


def test_exo_model_identifier_is_the_fmus():
    """The identifier the scenario compares with is the exoskeleton FMU's model name."""
    from plant_fmu.fmu import MODEL_NAME
    assert EXO_MODEL_IDENTIFIER == MODEL_NAME


def test_model_comes_from_the_model_identifier_not_the_file_name(test_fmus, exo_fmu,
                                                                  tmp_path):
    """No FMU or an FMU whose modelIdentifier is ExoPlant is the exoskeleton, whatever its
    file is called; another FMU named ExoPlant.fmu, or an unreadable file, is generic."""
    assert model_of_fmu(None) == "exoskeleton"
    renamed = shutil.copy(exo_fmu, tmp_path / "my_exo.fmu")
    assert model_of_fmu(tmp_path / "my_exo.fmu") == "exoskeleton" and renamed
    (tmp_path / "foreign").mkdir()
    disguised = shutil.copy(test_fmus["TenJoint"], tmp_path / "foreign" / "ExoPlant.fmu")
    assert model_of_fmu(tmp_path / "foreign" / "ExoPlant.fmu") == "generic" and disguised
    assert model_of_fmu(tmp_path / "missing.fmu") == "generic"


def test_foreign_ten_joint_fmu_gets_the_generic_defaults(test_fmus, tmp_path):
    """A foreign FMU with 10 joints is generic: the controller gets the [generic] tuning
    (alpha, unlimited torque), not the exoskeleton's Mbar and torque limits."""
    scenario = load_scenario(_ten_joint_scenario(tmp_path, test_fmus["TenJoint"]))
    assert scenario.plant.model == "generic" and not scenario.is_exoskeleton
    built = build_system(scenario)
    try:
        law = built.system.component("controller").law
    finally:
        built.system.free()
    generic = load_tuning()["generic"]
    assert built.params is None
    assert law.config.alpha == (generic["alpha"],) * 10
    assert law.config.tau_max == (math.inf,) * 10 != ExoParams().tau_max


def test_model_key_overrides_the_fmu(test_fmus, tmp_path):
    """plant.model = "exoskeleton" makes a foreign 10-joint FMU the exoskeleton; a bad model
    or an exoskeleton of another joint count is a ConfigError naming the key."""
    toml = _ten_joint_scenario(tmp_path, test_fmus["TenJoint"], 'model = "exoskeleton"')
    assert load_scenario(toml).plant.model == "exoskeleton"
    for extra, key in (('model = "robot"', "plant.model"),
                       ('model = "exoskeleton"\nn_joints = 2', "plant.n_joints")):
        with pytest.raises(ConfigError) as info:
            load_scenario(_ten_joint_scenario(tmp_path, test_fmus["TenJoint"], extra))
        assert info.value.key == key


def test_foreign_ten_joint_run_has_no_exoskeleton_summary(test_fmus, tmp_path):
    """The run on the foreign 10-joint FMU completes and reports no exoskeleton metrics."""
    out = tmp_path / "out"
    toml = _ten_joint_scenario(tmp_path, test_fmus["TenJoint"])
    assert main(["run", "--config", str(toml), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and s["terrain"] is None and s["base"] is None
    assert s["fallen"] is None and len(s["rms_error_rad"]) == 10

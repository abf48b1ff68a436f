"""``[plant] actuators``: presets become the plant FMU's start values, single parameters
override them, tuned tables name their preset and a mismatch warns in one line."""

from __future__ import annotations

from pathlib import Path

import pytest

from confcheck import ConfigError
from controller.law_tables import law_overrides, tuned_on
from orchestrator.exo.scenario import scenario_from_mapping
from orchestrator.exo.scenario.build import build_system
from plant_fmu.actuators import preset_parameters


def _starts(doc: dict) -> dict:
    built = build_system(scenario_from_mapping(doc))
    try:
        return dict(built.system.start_values["plant"])
    finally:
        built.system.free()


def test_preset_values_reach_the_plant_and_parameters_override_them() -> None:
    """harmonic-drive sets every preset value as a plant start value; a [plant] parameters
    key wins over the preset's value."""
    starts = _starts({"plant": {"actuators": "harmonic-drive",
                                "parameters": {"encoder_bits[3]": 16}}})
    for k, v in preset_parameters("harmonic-drive").items():
        assert starts[k] == (16 if k == "encoder_bits[3]" else v), k


def test_the_exoskeletons_default_preset_is_harmonic_drive() -> None:
    """No [plant] actuators: the exoskeleton runs on harmonic-drive (the bench's default is
    a plant like hardware), a generic plant on ideal joints."""
    assert scenario_from_mapping({}).plant.actuators == "harmonic-drive"
    generic = scenario_from_mapping({"plant": {"model": "generic", "n_joints": 2},
                                     "reference": {"csv": str(Path(__file__))}})
    assert generic.plant.actuators == "ideal"


def test_ideal_sets_no_actuator_parameter() -> None:
    """ideal adds no actuator value: the plant keeps its FMU defaults (the ideal joint)."""
    starts = _starts({"plant": {"actuators": "ideal"}})
    assert not {k for k in starts if k.startswith(("encoder_bits", "actuation_delay",
                                                  "coulomb_friction", "armature"))}


def test_unknown_preset_is_a_config_error() -> None:
    """An unknown preset names plant.actuators and the known ones."""
    with pytest.raises(ConfigError, match=r"plant\.actuators.*harmonic-drive"):
        scenario_from_mapping({"plant": {"actuators": "direct-drive"}})


def test_generic_plant_has_no_presets() -> None:
    """A preset on a generic plant is a config error naming plant.actuators."""
    with pytest.raises(ConfigError, match=r"plant\.actuators"):
        scenario_from_mapping({"plant": {"model": "generic", "n_joints": 2,
                                         "actuators": "harmonic-drive"},
                               "reference": {"csv": str(Path(__file__))}})


def test_a_preset_without_tuning_takes_its_packaged_gains(capfd) -> None:
    """No [controller] tuning on harmonic-drive: the packaged harmonic-drive file, whose
    tables were tuned on that preset, and no warning."""
    sc = scenario_from_mapping({"plant": {"actuators": "harmonic-drive"}})
    assert Path(sc.controller.tuning).name == "tuning_harmonic-drive.toml"
    build_system(sc).system.free()
    assert "warning" not in capfd.readouterr().err


def test_gains_tuned_on_another_preset_warn_in_one_line(capfd) -> None:
    """The ideal plant's packaged tables on a harmonic-drive plant: one warning line naming
    the law, both presets and the key."""
    import controller
    from controller.tuning import TUNING_FILE
    packaged = str(Path(controller.__file__).parent / TUNING_FILE)
    sc = scenario_from_mapping({"plant": {"actuators": "harmonic-drive"},
                                "controller": {"type": "pid", "tuning": packaged}})
    build_system(sc).system.free()
    err = [ln for ln in capfd.readouterr().err.splitlines() if "warning" in ln]
    assert len(err) == 1
    assert "pid" in err[0] and "'ideal'" in err[0] and "'harmonic-drive'" in err[0]
    assert "[plant] actuators" in err[0]


def test_tables_name_their_preset() -> None:
    """tuned_on reads a table's actuators key (ideal when absent, None without a table);
    law_overrides accepts the key and returns the gains only."""
    section = {"pid": {"Kp": 1.0, "actuators": "harmonic-drive"}, "tde-ipid": {"Kp": 2.0}}
    assert tuned_on(section, "pid") == "harmonic-drive"
    assert tuned_on(section, "tde-ipid") == "ideal"
    assert tuned_on(section, "tde-ipidesmc") is None
    assert law_overrides(section, "pid", 10, "f") == {"Kp": [1.0] * 10}
    with pytest.raises(ConfigError, match="actuators"):
        law_overrides({"pid": {"actuators": 3}}, "pid", 10, "f")


def test_the_nominal_model_carries_the_presets_reflected_inertia() -> None:
    """On harmonic-drive the laws' nominal model has the preset's armature (a parameter
    overrides one joint), so the common procedure's TDE Mbar grows by the ratio of the
    coupled kappa of the two models; ideal keeps ExoParams() (the paper's setting)."""
    import numpy as np

    from controller.factory import make_config
    from orchestrator.exo.scenario.build import _nominal_params
    from plant_fmu.params import ExoParams

    hd = scenario_from_mapping({"plant": {"actuators": "harmonic-drive",
                                          "parameters": {"armature[2]": 0.5}}})
    p = _nominal_params(hd)
    assert p.armature == (1.0, 0.5) + (1.0,) * 8
    assert _nominal_params(scenario_from_mapping({"plant": {"actuators": "ideal"}})) == ExoParams()
    ideal = make_config("tde-ipid", dt=1e-3, tuning="common")
    heavy = make_config("tde-ipid", dt=1e-3, tuning="common", params=p)
    ratio = np.array(ideal.alpha) / np.array(heavy.alpha)  # Mbar_heavy / Mbar_ideal
    assert np.allclose(ratio, ratio[0]) and ratio[0] > 1.5


def test_every_plant_preset_has_packaged_gains() -> None:
    """The presets the controller has gains for (the controller FMU's ``actuators`` values)
    are exactly the plant's presets: a new plant preset needs its tuned tables."""
    from controller.tuning import packaged_presets
    from plant_fmu.actuators import PRESETS
    assert packaged_presets()[0] == "ideal" and set(packaged_presets()) == set(PRESETS)

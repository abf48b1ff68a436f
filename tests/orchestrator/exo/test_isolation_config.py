"""The isolation keys of a scenario and the in-process/isolated choice by model identifier."""

from __future__ import annotations

import pickle

import pytest

from confcheck import ConfigError
from orchestrator.cosim.errors import FMIStatusError, FMUProcessError, LogRecord
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.isolated import IsolatedFMUComponent
from orchestrator.cosim.open_fmu import model_identifier, open_fmu
from orchestrator.exo.scenario import scenario_from_mapping
from orchestrator.exo.scenario.build import EXO_MODEL_IDENTIFIER, exo_fmu_path


def test_exo_model_identifier_is_the_plants_model_name():
    """The identifier trusted by default is the one the plant FMU is built with."""
    from plant_fmu.fmu import MODEL_NAME
    assert EXO_MODEL_IDENTIFIER == MODEL_NAME == model_identifier(exo_fmu_path())


def test_isolation_keys_default_and_validate():
    """isolate = None (by identifier), 4096 MiB, no CPU limit, 60 s step timeout; bad
    values raise ConfigError naming the key."""
    s = scenario_from_mapping({})
    assert (s.plant.isolate, s.plant.memory_limit_mb, s.plant.cpu_limit_s,
            s.master.step_timeout) == (None, 4096.0, 0.0, 60.0)
    for data, key in [({"plant": {"isolate": "yes"}}, "plant.isolate"),
                      ({"plant": {"memory_limit_mb": -1}}, "plant.memory_limit_mb"),
                      ({"plant": {"cpu_limit_s": "1"}}, "plant.cpu_limit_s"),
                      ({"master": {"step_timeout": -0.5}}, "master.step_timeout")]:
        with pytest.raises(ConfigError) as info:
            scenario_from_mapping(data)
        assert info.value.key == key


def test_open_fmu_isolates_untrusted_identifiers(test_fmus):
    """By default our ExoPlant loads in process, any other FMU (here Gain) in a child."""
    exo = open_fmu("plant", exo_fmu_path(), trusted=(EXO_MODEL_IDENTIFIER,))
    other = open_fmu("plant", test_fmus["Gain"], trusted=(EXO_MODEL_IDENTIFIER,))
    forced = open_fmu("plant", exo_fmu_path(), isolate=True, trusted=(EXO_MODEL_IDENTIFIER,))
    try:
        assert type(exo) is FMUComponent
        assert type(other) is IsolatedFMUComponent and type(forced) is IsolatedFMUComponent
        assert other.variables.keys() == FMUComponent("x", test_fmus["Gain"]).variables.keys()
    finally:
        for c in (exo, other, forced):
            c.free()


@pytest.mark.parametrize("exc", [
    FMIStatusError("plant", "fmi2DoStep", 3, 0.3, [LogRecord(3, "logStatusError", "boom")]),
    FMUProcessError("plant", "fmi2DoStep", 0.3, "the FMU's process was killed by SIGSEGV"),
])
def test_errors_crossing_the_process_boundary_pickle(exc):
    """The child sends these back pickled: same type, message and data."""
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is type(exc) and str(back) == str(exc) and vars(back) == vars(exc)

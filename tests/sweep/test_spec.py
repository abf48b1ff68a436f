"""Spec parsing and run planning: grids, draws, common random numbers, stable run ids."""

from __future__ import annotations

import numpy as np
import pytest

from confcheck import ConfigError
from orchestrator.cosim.sweep.paths import get_path
from orchestrator.exo.sweep import plan_runs, sweep_spec_from_mapping


def _plan(data: dict) -> list:
    return plan_runs(sweep_spec_from_mapping(data))


def test_grid_is_full_factorial_with_linspace_ranges():
    """start/stop/num is numpy.linspace with endpoints; the last grid key varies fastest."""
    tasks = _plan({"grid": {"plant.parameters.payload_mass": {"start": 0.0, "stop": 30.0,
                                                               "num": 4},
                            "controller.type": ["pid", "tde-ipid"]}})
    assert len(tasks) == 8
    got = [(t.values_dict["plant.parameters.payload_mass"], t.values_dict["controller.type"])
           for t in tasks]
    assert got == [(m, c) for m in (0.0, 10.0, 20.0, 30.0) for c in ("pid", "tde-ipid")]
    assert get_path(tasks[3].document, "plant.parameters.payload_mass") == 10.0
    assert tasks[3].document["controller"]["type"] == "tde-ipid"


def test_nested_tables_mean_the_same_as_quoted_dotted_keys():
    """`[grid.plant.parameters] m = [...]` plans the same runs as `"plant.parameters.m"`."""
    a = _plan({"grid": {"plant.parameters.m": [1.0, 2.0]}, "set": {"gait.steps": 3}})
    b = _plan({"grid": {"plant": {"parameters": {"m": [1.0, 2.0]}}},
               "set": {"gait": {"steps": 3}}})
    assert [t.document for t in a] == [t.document for t in b]
    assert [t.run_id for t in a] == [t.run_id for t in b]


def test_draws_are_common_random_numbers_across_the_grid():
    """Draw j has the same values (and noise seed) at every grid point; draws differ in j."""
    tasks = _plan({"grid": {"controller.type": ["pid", "tde-ipid", "tde-ipidesmc"]},
                   "random": {"count": 5, "seed": 1,
                              "disturbance.push_force": {"uniform": [0.0, 80.0]},
                              "plant.parameters.body_mass": {"normal": [70.0, 10.0],
                                                             "min": 50.0}}})
    assert len(tasks) == 15
    for j in range(5):
        same = [t for t in tasks if t.draw == j]
        drawn = {(t.values_dict["disturbance.push_force"],
                  t.values_dict["plant.parameters.body_mass"],
                  t.values_dict["disturbance.seed"]) for t in same}
        assert len(drawn) == 1
    forces = [t.values_dict["disturbance.push_force"] for t in tasks if t.grid_index == 0]
    assert len(set(forces)) == 5 and all(0.0 <= f < 80.0 for f in forces)
    assert min(t.values_dict["plant.parameters.body_mass"] for t in tasks) >= 50.0


def test_adding_a_random_quantity_keeps_the_other_draws():
    """Each path has its own stream: adding a quantity leaves the others' draws unchanged."""
    one = {"count": 4, "seed": 9, "disturbance.push_force": {"uniform": [0.0, 80.0]}}
    two = {**one, "plant.parameters.friction": {"uniform": [0.5, 1.0]}}
    f1 = [t.values_dict["disturbance.push_force"] for t in _plan({"random": one})]
    f2 = [t.values_dict["disturbance.push_force"] for t in _plan({"random": two})]
    assert f1 == f2


def test_uniform_draws_match_the_distribution():
    """2000 uniform draws on [2, 6) have mean 4 ± 0.1 and variance 16/12 ± 10 %."""
    tasks = _plan({"random": {"count": 2000, "seed": 3,
                              "master.step": {"uniform": [2.0, 6.0]}}})
    x = np.array([t.values_dict["master.step"] for t in tasks])
    assert abs(x.mean() - 4.0) < 0.1 and abs(x.var() / (16 / 12) - 1) < 0.1
    assert x.min() >= 2.0 and x.max() < 6.0


def test_run_ids_are_stable_and_follow_the_values():
    """Ids do not depend on position or on unrelated edits; different values, different ids."""
    a = _plan({"grid": {"plant.parameters.m": [1.0, 2.0, 3.0]}})
    b = _plan({"grid": {"plant.parameters.m": [3.0, 2.0]}, "set": {"gait.steps": 2}})
    ids_a = {t.values_dict["plant.parameters.m"]: t.run_id for t in a}
    ids_b = {t.values_dict["plant.parameters.m"]: t.run_id for t in b}
    assert ids_a[2.0] == ids_b[2.0] and ids_a[3.0] == ids_b[3.0]
    assert len(set(ids_a.values())) == 3


def test_set_and_varied_twice_is_rejected():
    """A path fixed in [set] and varied in [grid] is an error naming it."""
    with pytest.raises(ConfigError, match="set.gait.steps"):
        sweep_spec_from_mapping({"set": {"gait.steps": 2}, "grid": {"gait.steps": [1, 2]}})

"""Gait optimisation on Dask: same optimum as a serial map, the command's files, fitness."""

from __future__ import annotations

import json
import math

import pytest

from controller.gait import GaitConfig
from controller.gait.optimize import PARAM_NAMES, optimize_gait
from orchestrator.cli import main
from orchestrator.cosim.sweep.dask_map import DaskMap
from orchestrator.exo.scenario import load_scenario
from orchestrator.exo.sweep.gait_fitness import PhysicsFitness
from plant_fmu.params import ExoParams
from tests.controller.gait.planned_cost import planned_objective


def test_dask_map_equals_builtin_map_in_order(client):
    """DaskMap(client)(f, xs) == list(map(f, xs)) for chunked and unchunked use."""
    xs = [float(i) for i in range(11)]
    assert DaskMap(client)(math.sqrt, xs) == [math.sqrt(x) for x in xs]
    assert DaskMap(client, chunked=False)(math.exp, xs[:3]) == [math.exp(x) for x in xs[:3]]
    assert DaskMap(client)(math.sqrt, []) == []


def test_optimum_on_dask_equals_the_serial_optimum(client):
    """Differential evolution through DaskMap gives bit-identical results to the builtin
    map with the same seed (scipy evaluates a whole generation through either), and its
    reported objective equals the penalised objective of its x re-planned independently
    (plan_gait), which is not above the re-planned start (measured: equal, 1.334)."""
    cfg = GaitConfig(steps=2)
    a = optimize_gait(cfg, seed=3, maxiter=3, popsize=4, workers=DaskMap(client))
    b = optimize_gait(cfg, seed=3, maxiter=3, popsize=4, workers=map)
    assert a.x == b.x and a.J == b.J and a.nfev == b.nfev
    params = ExoParams()
    J, obj = planned_objective(cfg, params, a.x, penalty=1e4)
    _, obj_start = planned_objective(cfg, params, {n: getattr(cfg, n) for n in PARAM_NAMES},
                                     penalty=1e4)
    assert a.J == pytest.approx(J, rel=1e-12) and a.objective == pytest.approx(obj, rel=1e-12)
    assert obj <= obj_start * (1.0 + 1e-12)


def test_command_writes_optimum_and_a_loadable_gait_section(tmp_path, capsys):
    """`exocosim optimize-gait` writes optimum.json, whose J and objective equal those of its
    x re-planned independently (plan_gait) and are not above the re-planned start, and a
    gait.toml whose [gait] loads as a scenario with those values."""
    out = tmp_path / "opt"
    assert main(["optimize-gait", "--workers", "2", "--maxiter", "2", "--popsize", "3",
                 "--out", str(out)]) == 0
    assert "optimum (planned-zmp" in capsys.readouterr().out
    rep = json.loads((out / "optimum.json").read_text())
    assert rep["nfev"] > 0
    cfg, params = load_scenario(None).gait, ExoParams()
    J, obj = planned_objective(cfg, params, rep["x"], penalty=1e4)
    _, obj_start = planned_objective(cfg, params, {n: getattr(cfg, n) for n in PARAM_NAMES},
                                     penalty=1e4)
    assert rep["J"] == pytest.approx(J, rel=1e-12)
    assert rep["objective"] == pytest.approx(obj, rel=1e-12)
    assert obj <= obj_start * (1.0 + 1e-12)
    sc = load_scenario(out / "gait.toml")
    assert sc.gait.x_sd == rep["x"]["x_sd"] and sc.gait.y_ed == rep["x"]["y_ed"]


def test_physics_fitness_scale(tmp_path):
    """A short walk that stays up scores in [0, 1); an unplannable candidate scores 3."""
    doc = {"gait": {"steps": 2}, "master": {"stop_time": 0.3}}
    fit = PhysicsFitness(doc, str(tmp_path), ("x_sd", "x_ed", "y_sd", "y_ed"), 5.64)
    d = fit.details([0.1237, 0.2, 0.0213, 0.0522])
    assert d["status"] == "completed" and 0.0 <= d["fitness"] < 1.0
    assert fit([5.0, 5.0, 0.0213, 0.0522]) == 3.0

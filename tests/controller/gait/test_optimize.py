"""Differential-evolution optimisation of (x_sd, x_ed, y_sd, y_ed): lowers J, reproducible."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait import GaitConfig
from controller.gait.optimize import PARAM_NAMES, GaitCost, optimize_gait
from plant_fmu.params import ExoParams
from tests.controller.gait.planned_cost import planned_objective

P = ExoParams()
# a short plan on a coarse J grid, from a deliberately poor starting point
CFG = GaitConfig(steps=1, dt_opt=0.02, x_sd=0.08, x_ed=0.25, y_sd=0.01, y_ed=0.08)
KW = {"maxiter": 4, "popsize": 5, "penalty": 0.0}


def test_optimizer_lowers_J_from_its_start():
    """The paper's J (no penalty) of the returned parameters, re-planned independently with
    plan_gait, equals the reported J and is below a fifth of the re-planned J at the start
    (measured 0.549 against 5.80 m²)."""
    res = optimize_gait(CFG, P, seed=3, **KW)
    start = {n: getattr(CFG, n) for n in PARAM_NAMES}
    J_best, _ = planned_objective(CFG, P, res.x, penalty=0.0)
    J_start, _ = planned_objective(CFG, P, start, penalty=0.0)
    assert res.J == pytest.approx(J_best, rel=1e-12)
    assert res.J_start == pytest.approx(J_start, rel=1e-12)
    assert J_best < 0.2 * J_start


def test_unreachable_parameters_cost_infinity():
    """Parameters whose hip path leaves an ankle out of reach get J = inf (never chosen)."""
    J, _, obj = GaitCost(CFG, P).evaluate([0.05, 0.28, 0.0, 0.09])
    assert J == np.inf and obj == 1e12


def test_optimizer_reproducible_and_accepts_map_like_workers():
    """The same seed gives the same optimum, serially and through a map-like ``workers``."""
    a = optimize_gait(CFG, P, seed=7, **KW)
    b = optimize_gait(CFG, P, seed=7, **KW)
    c = optimize_gait(CFG, P, seed=7, workers=map, **KW)
    assert a.x == b.x
    assert a.nfev == b.nfev
    J_c, _ = planned_objective(CFG, P, c.x, penalty=0.0)
    J_start, _ = planned_objective(CFG, P, {n: getattr(CFG, n) for n in PARAM_NAMES},
                                   penalty=0.0)
    assert c.J == pytest.approx(J_c, rel=1e-12) and J_c < J_start


def test_cost_penalises_margin_shortfall():
    """The penalised objective equals J when the ZMP keeps the margins and exceeds it
    otherwise."""
    good = GaitCost(GaitConfig(steps=1), P, penalty=1e4, min_margin=0.01, min_ds_margin=0.02)
    J, m, obj = good.evaluate([good.config.x_sd, good.config.x_ed, good.config.y_sd,
                               good.config.y_ed])
    assert m >= 0.01 and obj == J
    J, m, obj = good.evaluate([0.08, 0.25, 0.01, 0.08])
    assert np.isfinite(J) and m < 0.01 and obj > J


def test_cost_penalises_a_double_support_zmp_beyond_a_foot():
    """With the former flat start/stop offsets (y_start 0.0121 m) the start gait's ZMP passes
    the left foot's centre line in double support: the penalised objective exceeds the one
    without the double-support term, and both equal the objective re-planned independently
    with plan_gait (the band computed from the plan's own ZMP and ankle arrays)."""
    names = ("x_start", "x_stop", "y_start", "y_stop")
    cfg = GaitConfig(steps=1)
    x = {"x_start": 0.0075, "x_stop": 0.0035, "y_start": 0.0121, "y_stop": 0.0103}
    cfg = cfg.replace(y_sd_start=cfg.y_sd, y_sd_stop=cfg.y_sd)
    with_ds = GaitCost(cfg, P, penalty=1e4, names=names).evaluate(list(x.values()))
    without = GaitCost(cfg, P, penalty=1e4, min_ds_margin=-np.inf,
                       names=names).evaluate(list(x.values()))
    _, planned = planned_objective(cfg, P, x, penalty=1e4)
    _, planned_without = planned_objective(cfg, P, x, penalty=1e4, min_ds_margin=-np.inf)
    assert with_ds[2] > without[2] + 1.0
    assert with_ds[2] == pytest.approx(planned, rel=1e-9)
    assert without[2] == pytest.approx(planned_without, rel=1e-9)

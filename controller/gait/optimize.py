"""Evolutionary optimisation of ``(x_sd, x_ed, y_sd, y_ed)`` (paper §3, Eq. 15-18).

The paper maximises the GA fitness ``C_max - J``; we minimise ``J`` itself with
``scipy.optimize.differential_evolution`` (selection, crossover and mutation are scipy's),
seeded, with an optional map-like ``workers`` (e.g. ``dask.distributed.Client.map``
wrapped to return a list, or ``multiprocessing.Pool.map``). Samples for J are taken every
``config.dt_opt``. A penalty keeps the planned ZMP at least ``min_margin`` inside the
support polygon, in double support at least ``min_ds_margin`` inside the band between the
two feet (:func:`~controller.gait.planner.double_support_margin`: neither stance foot is
planned to carry nothing), and the joints inside ``ExoParams.q_min/q_max``: the objective
is ``J + penalty · (Σ max(0, min_margin - margin)² + Σ_DS max(0, min_ds_margin -
ds_margin)² + Σ_joints excess² / 3)`` [m², rad²] (``penalty = 0`` gives the paper's pure J).

The evaluator :class:`GaitCost` precomputes everything that does not depend on the four
parameters (timeline, ankle trajectories, hip z, support polygons) so that one J costs a
hip spline, the IK and the ZMP on ``~T/dt_opt`` samples.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import differential_evolution

from confcheck import ConfigError
from controller.errors import PlanningError
from controller.gait.config import GaitConfig
from controller.gait.footsteps import build_timeline
from controller.gait.planner import (
    H_DIFF,
    double_support_margin,
    kinematic_state,
    sample_times,
    support_of,
    trailing_pitch,
    with_trailing_pitch,
    zmp_and_margin,
)
from controller.gait.trajectories import ankle_trajectory, foot_pitch, hip_knots
from controller.gait.zmp import cost_J, cost_weights, polygon_edges
from plant_fmu.params import ExoParams

__all__ = [
    "DEFAULT_BOUNDS",
    "PAPER_OPTIMUM",
    "PARAM_NAMES",
    "GaitCost",
    "OptimumResult",
    "optimize_gait",
]

PARAM_NAMES: tuple[str, ...] = ("x_sd", "x_ed", "y_sd", "y_ed")
"""Optimised parameters, in the order of the vector ``x``."""

DEFAULT_BOUNDS: tuple[tuple[float, float], ...] = ((0.0, 0.25), (0.05, 0.30), (0.0, 0.06),
                                                  (0.02, 0.10))
"""Search bounds [m] for ``x_sd, x_ed, y_sd, y_ed`` (step 0.30 m, ankles at ±0.11 m)."""

PAPER_OPTIMUM: dict[str, float] = {"x_sd": 0.2, "x_ed": 0.33, "y_sd": 0.036, "y_ed": 0.08}
"""The paper's optimum [m] (its own D_s and model are not given)."""


class GaitCost:
    """Picklable cost ``x = (x_sd, x_ed, y_sd, y_ed) [m] -> J [m²]`` on the ``dt_opt`` grid.

    Parameters
    ----------
    config : GaitConfig
    params : ExoParams
    penalty : float [1/m²·m²]
        Weight of the margin penalty (0: the paper's J).
    min_margin : float [m]
        Required ZMP margin inside the support polygon.
    min_ds_margin : float [m]
        Required double-support margin inside the band between the feet (``-inf``: none).
    names : sequence of str
        Config fields that ``x`` sets (default the paper's four; the start/stop offsets
        ``x_start, x_stop, y_start, y_stop, y_sd_start, y_sd_stop`` may be added).
    """

    def __init__(self, config: GaitConfig, params: ExoParams, *, penalty: float = 1e4,
                 min_margin: float = 0.02, min_ds_margin: float = 0.02,
                 names: Sequence[str] = PARAM_NAMES) -> None:
        self.config, self.params, self.names = config, params, tuple(names)
        self.penalty, self.min_margin = penalty, min_margin
        self.min_ds_margin = min_ds_margin
        self.timeline = build_timeline(config, params)
        self.t = sample_times(self.timeline.t_end, config.dt_opt)
        self.support = support_of(config, params, self.timeline, self.t)
        self.t3 = np.concatenate([self.t - H_DIFF, self.t, self.t + H_DIFF])
        self.ankles3 = (ankle_trajectory(config, params, self.timeline, "right", self.t3),
                        ankle_trajectory(config, params, self.timeline, "left", self.t3))
        self.pitches3 = (foot_pitch(config, self.timeline, "right", self.t3),
                         foot_pitch(config, self.timeline, "left", self.t3))
        self.edges = polygon_edges(self.support.polygons, self.support.polygon_index)
        n = self.t.shape[0]  # the feet's y on the cost grid (middle third of t3)
        self.y_feet = (self.ankles3[0][n:2 * n, 1], self.ankles3[1][n:2 * n, 1])
        self.q_min, self.q_max = np.array(params.q_min), np.array(params.q_max)
        self.weights = cost_weights(params.foot_width, params.foot_length)

    def evaluate(self, x: ArrayLike) -> tuple[float, float, float]:
        """``(J, min_margin [m], penalised objective)`` for parameters ``x`` [m]."""
        try:
            cfg = self.config.replace(**{n: float(v) for n, v in zip(self.names, x)})
            knots = hip_knots(cfg, self.timeline, cfg.x_sd, cfg.x_ed, cfg.y_sd, cfg.y_ed)
            _, q, coms = kinematic_state(cfg, self.params, knots, self.ankles3, self.t3,
                                         self.pitches3)
            n = self.t.shape[0]  # plan_gait's trailing swing-foot pitch, on the middle third
            mid = slice(n, 2 * n)
            extra = trailing_pitch(cfg, self.params, self.timeline, self.t, q[mid],
                                   (self.ankles3[0][mid], self.ankles3[1][mid]))
            if extra["right"] or extra["left"]:
                pitches = (with_trailing_pitch(extra["right"], self.pitches3[0], self.t3),
                           with_trailing_pitch(extra["left"], self.pitches3[1], self.t3))
                _, q, coms = kinematic_state(cfg, self.params, knots, self.ankles3, self.t3,
                                             pitches)
        except (PlanningError, ConfigError):
            return np.inf, -np.inf, 1e12
        over = np.maximum(0.0, q - self.q_max) + np.maximum(0.0, self.q_min - q)
        zmp, margin = zmp_and_margin(self.params, self.support, tuple(np.split(coms, 3)),
                                     H_DIFF, self.edges)
        w = self.support.walking
        J_s, J_d = cost_J(zmp[w], self.support.centre[w], self.support.phase[w] > 0,
                          *self.weights)
        J = J_s + J_d
        short = np.maximum(0.0, self.min_margin - margin)
        ds = double_support_margin(zmp[:, 1], *self.y_feet, self.support.stance_flags)
        short_ds = np.maximum(0.0, self.min_ds_margin - ds)
        excess = (float(np.sum(short * short)) + float(np.sum(short_ds * short_ds))
                  + float(np.sum(over * over)) / 3.0)
        return J, float(margin.min()), J + self.penalty * excess

    def __call__(self, x: ArrayLike) -> float:
        """Penalised objective for ``x`` (what the optimiser minimises)."""
        return self.evaluate(x)[2]


@dataclass(frozen=True)
class OptimumResult:
    """Result of :func:`optimize_gait`.

    Attributes
    ----------
    x : dict of str to float [m]
        Optimum ``x_sd, x_ed, y_sd, y_ed``.
    J, J_start : float [m²]
        Cost J at the optimum and at the starting (config's) parameters, on the dt_opt grid.
    min_margin, min_margin_start : float [m]
    objective, objective_start : float
        Penalised objective at the optimum / start.
    nfev : int
        Cost evaluations.
    config : GaitConfig
        The input config with the optimum applied.
    """

    x: dict[str, float]
    J: float
    J_start: float
    min_margin: float
    min_margin_start: float
    objective: float
    objective_start: float
    nfev: int
    config: GaitConfig


def optimize_gait(config: GaitConfig, params: ExoParams | None = None, *,
                  bounds: Sequence[tuple[float, float]] = DEFAULT_BOUNDS, seed: int = 0,
                  maxiter: int = 30, popsize: int = 10, tol: float = 1e-6,
                  workers: int | Callable[..., Any] = 1, penalty: float = 1e4,
                  min_margin: float = 0.02, min_ds_margin: float = 0.02,
                  polish: bool = False, names: Sequence[str] = PARAM_NAMES) -> OptimumResult:
    """Minimise the (penalised) cost J over ``(x_sd, x_ed, y_sd, y_ed)`` within ``bounds``.

    The config's own values seed the initial population (``x0``), so the result is never
    worse than the start. Reproducible for a given ``seed`` (and serial or map-like
    ``workers``: scipy evaluates a whole generation through ``workers``).
    """
    params = ExoParams() if params is None else params
    if len(bounds) != len(names):
        raise ValueError(f"optimize_gait: {len(bounds)} bounds for {len(names)} parameters")
    cost = GaitCost(config, params, penalty=penalty, min_margin=min_margin,
                    min_ds_margin=min_ds_margin, names=names)
    x0 = np.array([getattr(config, n) for n in names])
    lo = np.array([b[0] for b in bounds])
    hi = np.array([b[1] for b in bounds])
    x0c = np.clip(x0, lo, hi)
    J0, m0, obj0 = cost.evaluate(x0c)
    res = differential_evolution(cost, bounds=list(bounds), seed=seed, maxiter=maxiter,
                                 popsize=popsize, tol=tol, workers=workers, x0=x0c,
                                 polish=polish, updating="deferred" if workers != 1
                                 else "immediate")
    J, m, obj = cost.evaluate(res.x)
    best = {n: float(v) for n, v in zip(names, res.x)}
    return OptimumResult(x=best, J=J, J_start=J0, min_margin=m, min_margin_start=m0,
                         objective=obj, objective_start=obj0, nfev=int(res.nfev),
                         config=config.replace(**best))

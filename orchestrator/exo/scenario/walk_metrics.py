"""Walking measured from the physics: touchdowns, distance, landing and ZMP errors, success,
and the stumble keys of :mod:`orchestrator.exo.scenario.stumbles`.

Every number here comes from the plant's recorded outputs (foot forces, ankle and pelvis
positions, measured ZMP); the plan only supplies what the walk is compared with (planned
footprints, planned ZMP, planned distance).

Touchdown rule
--------------
A foot is *unloaded* while its vertical force is below :data:`UNLOADED_FRACTION` of the
body weight and *loaded* at or above :data:`LOADED_FRACTION` of it. The body weight
``W`` [N] is measured too: the median total vertical ground force of the samples where it is
positive (a standing or walking body carries its weight on its feet on average). A swing is
an unloaded stretch of at least :data:`MIN_UNLOADED_S` [s] without a break during which the
ankle rose at least :data:`MIN_LIFT_M` [m] above its height just before the stretch and the
foot was off the ground (below :data:`~orchestrator.exo.scenario.stumbles.CLEAR_FRACTION`
of the weight) for at least :data:`MIN_CLEAR_S` [s] in all: a foot that is only unweighted,
as in the sideways counter-movement that starts a gait, or a toe that drags under 5 % of
the weight while the heel lifts the ankle, has not swung. Its touchdown is the first loaded
sample after it; each swing counts once, and the two initial footprints (loaded from the
start) count as none.

Landing error
-------------
The k-th touchdown of a foot is compared with the k-th footprint after the two initial
ones that the plan gives that foot (``landing_error_plan_max_m``) and with the footprint
the controller aimed that foot at (``landing_error_max_m``, ``landing_error_rms_m``): the
recorded ``stabilizer.aim_right[1..2]`` / ``stabilizer.aim_left[1..2]`` at the touchdown
sample, the footprint the stabiliser held while the foot was unloaded (the plan's plus the
re-anchoring shift plus the capture-point step adjustment,
:attr:`controller.stabilizer.Stabilizer.aim`). Without those columns (no stabiliser) the
aimed footprint is the plan's and the two keys are equal (also for an SSP run, whose
controller FMU does not output the aim).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orchestrator.exo.scenario.stumbles import (
    CLEAR_FRACTION,
    pelvis_height_fraction,
    planned_swings,
    swing_windows,
    unplanned_lifts,
)

__all__ = [
    "LOADED_FRACTION",
    "MIN_CLEAR_S",
    "MIN_LIFT_M",
    "MIN_UNLOADED_S",
    "UNLOADED_FRACTION",
    "Touchdown",
    "body_weight",
    "touchdowns",
    "walk_metrics",
]

UNLOADED_FRACTION = 0.05
"""A foot carrying less than this fraction of the body weight is unloaded [-]."""

LOADED_FRACTION = 0.20
"""A foot carrying at least this fraction of the body weight is loaded [-]."""

MIN_UNLOADED_S = 0.1
"""Shortest unloaded stretch before a touchdown counts [s]."""

MIN_LIFT_M = 0.01
"""Least rise of the ankle during an unloaded stretch for it to be a swing [m]."""

MIN_CLEAR_S = 0.05
"""Least time off the ground during an unloaded stretch for it to be a swing [s]."""

SIDES = ("right", "left")

NONE_KEYS = {"steps_planned": None, "distance_walked_m": None, "planned_distance_m": None,
             "landing_error_rms_m": None, "landing_error_max_m": None,
             "landing_error_plan_max_m": None, "zmp_error_rms_m": None,
             "min_pelvis_height_m": None, "min_pelvis_height_fraction": None,
             "lateral_drift_m": None, "extra_touchdowns": None, "unplanned_lifts": None,
             "unplanned_lift_max_s": None, "walk_success": None}
"""The keys :func:`walk_metrics` returns, all ``None`` (no plan, or signals missing)."""


@dataclass(frozen=True)
class Touchdown:
    """One measured touchdown: ``side``, sample index ``k`` and time ``t`` [s]."""

    side: str
    k: int
    t: float


def body_weight(F_total: NDArray[np.float64]) -> float:
    """Measured body weight [N]: the median of the positive total vertical ground forces
    (0 when the feet never touch the ground)."""
    pos = F_total[F_total > 0.0]
    return float(np.median(pos)) if pos.size else 0.0


def touchdowns(t: NDArray[np.float64], F_z: NDArray[np.float64], z: NDArray[np.float64],
               weight: float, side: str = "right") -> list[Touchdown]:
    """Touchdowns of one foot by the module's rule.

    Parameters
    ----------
    t : (N,) ndarray
        Sample times [s], increasing.
    F_z : (N,) ndarray
        The foot's vertical ground force [N].
    z : (N,) ndarray
        The foot's ankle height [m].
    weight : float
        Body weight [N] the thresholds are fractions of (no touchdown when <= 0).
    side : str
        Label stored in the result.

    Returns
    -------
    list of Touchdown
        In time order.
    """
    out: list[Touchdown] = []
    if weight <= 0.0 or len(t) == 0:
        return out
    unloaded = F_z < UNLOADED_FRACTION * weight
    clear = F_z < CLEAR_FRACTION * weight
    loaded = F_z >= LOADED_FRACTION * weight
    hold = np.append(np.diff(t), 0.0)  # [s] each sample holds until the next
    since: float | None = None  # start time of the current unloaded stretch
    z0 = float(z[0])            # ankle height at the last sample before it
    lifted = False              # the ankle rose MIN_LIFT_M in it
    off = 0.0                   # [s] time off the ground in it
    armed = False               # a swing ended since the last touchdown
    for k in range(len(t)):
        if unloaded[k]:
            if since is None:
                since, lifted, off = float(t[k]), False, 0.0
            lifted = lifted or float(z[k]) - z0 >= MIN_LIFT_M
            off += float(hold[k]) if clear[k] else 0.0
            if (lifted and off >= MIN_CLEAR_S - 1e-12
                    and float(t[k]) - since >= MIN_UNLOADED_S - 1e-12):
                armed = True
            continue
        since, z0 = None, float(z[k])
        if armed and loaded[k]:
            out.append(Touchdown(side, k, float(t[k])))
            armed = False
    return out


def _col(rec: np.ndarray, name: str) -> NDArray[np.float64] | None:
    names = rec.dtype.names or ()
    return np.asarray(rec[name], dtype=float) if name in names else None


def _cols(rec: np.ndarray, names: list[str]) -> NDArray[np.float64] | None:
    cols = [_col(rec, n) for n in names]
    return None if any(c is None for c in cols) else np.column_stack(cols)


def walk_metrics(rec: np.ndarray, plan: Any, *, fallen: bool, completed: bool
                 ) -> dict[str, Any]:
    """The walking keys of ``summary.json`` (see the module docstring for the rules).

    Parameters
    ----------
    rec : structured ndarray
        The run's records (``time`` and ``plant.*`` columns).
    plan : GaitPlan or None
        The planned gait (footsteps, ZMP, hip path); ``None`` → every key ``None``.
    fallen : bool
        The plant reported a fall.
    completed : bool
        The master ran to the stop time.

    Returns
    -------
    dict
        ``steps_completed`` (measured touchdowns), ``steps_planned``, ``distance_walked_m``
        (pelvis x travelled) [m], ``planned_distance_m`` [m], ``landing_error_rms_m`` and
        ``landing_error_max_m`` (ankle xy at each touchdown vs the aimed footprint, k-th
        touchdown of a foot vs its k-th footprint; module docstring) [m], ``zmp_error_rms_m``
        (measured ZMP vs planned, samples with a foot in contact) [m],
        ``min_pelvis_height_m`` (world z) [m], ``walk_success``, and the stumble keys
        (:mod:`~orchestrator.exo.scenario.stumbles`): ``landing_error_plan_max_m`` [m],
        ``extra_touchdowns`` (per foot, touchdowns beyond its planned swings, summed),
        ``unplanned_lifts`` and ``unplanned_lift_max_s`` [s] (the longest one's clear
        time outside the swing windows, 0 without any), ``min_pelvis_height_fraction`` [-]
        and ``lateral_drift_m`` [m].
    """
    if plan is None or len(rec) == 0:
        return {"steps_completed": None, **NONE_KEYS}
    t = np.asarray(rec["time"], dtype=float)
    F = {s: _col(rec, f"plant.F_z_{s}") for s in SIDES}
    ankle = {s: _cols(rec, [f"plant.ankle_{s}[{i}]" for i in (1, 2, 3)]) for s in SIDES}
    pelvis = _cols(rec, [f"plant.pelvis_pos[{i}]" for i in (1, 2, 3)])
    zmp = _cols(rec, ["plant.zmp[1]", "plant.zmp[2]"])
    if any(v is None for v in (*F.values(), *ankle.values(), pelvis, zmp)):
        return {"steps_completed": None, **NONE_KEYS}
    weight = body_weight(F["right"] + F["left"])
    tds = {s: touchdowns(t, F[s], ankle[s][:, 2], weight, s) for s in SIDES}
    planned = {s: [f for f in plan.footsteps[2:] if f.side == s] for s in SIDES}
    errors, plan_errors = [], []
    for s in SIDES:
        aim = _cols(rec, [f"stabilizer.aim_{s}[1]", f"stabilizer.aim_{s}[2]"])
        for td, fp in zip(tds[s], planned[s]):
            x, y = ankle[s][td.k, 0], ankle[s][td.k, 1]
            plan_errors.append(float(np.hypot(x - fp.x, y - fp.y)))
            ax, ay = (fp.x, fp.y) if aim is None else aim[td.k]
            errors.append(float(np.hypot(x - ax, y - ay)))
    in_contact = (F["right"] + F["left"]) > 0.0
    zmp_plan = np.column_stack([np.interp(t, plan.t, plan.zmp[:, i]) for i in (0, 1)])
    dz = zmp[in_contact] - zmp_plan[in_contact]
    distance = float(pelvis[-1, 0] - pelvis[0, 0])
    planned_distance = float(plan.hip[-1, 0] - plan.hip[0, 0])
    every_swing = all(len(tds[s]) >= len(planned[s]) for s in SIDES)
    e = np.asarray(errors)
    e_plan = np.asarray(plan_errors)
    lifts = []
    for j, s in enumerate(SIDES):
        windows = swing_windows(planned_swings(plan.t, plan.stance_flags[:, j]),
                                [td.t for td in tds[s]])
        lifts += unplanned_lifts(t, F[s], weight, windows)
    plan_y = np.interp([t[0], t[-1]], plan.t, plan.hip[:, 1])
    ankle_z = np.column_stack([ankle[s][:, 2] for s in SIDES])
    return {
        "steps_completed": int(sum(len(v) for v in tds.values())),
        "steps_planned": int(len(plan.footsteps) - 2),
        "distance_walked_m": distance,
        "planned_distance_m": planned_distance,
        "landing_error_rms_m": float(np.sqrt(np.mean(e ** 2))) if e.size else None,
        "landing_error_max_m": float(e.max()) if e.size else None,
        "landing_error_plan_max_m": float(e_plan.max()) if e_plan.size else None,
        "zmp_error_rms_m": (float(np.sqrt(np.mean(np.sum(dz ** 2, axis=1)))) if dz.size
                            else None),
        "min_pelvis_height_m": float(pelvis[:, 2].min()),
        "min_pelvis_height_fraction": pelvis_height_fraction(t, pelvis[:, 2], ankle_z, plan),
        "lateral_drift_m": float((pelvis[-1, 1] - pelvis[0, 1]) - (plan_y[1] - plan_y[0])),
        "extra_touchdowns": int(sum(max(0, len(tds[s]) - len(planned[s])) for s in SIDES)),
        "unplanned_lifts": len(lifts),
        "unplanned_lift_max_s": max(lifts, default=0.0),
        "walk_success": bool(completed and not fallen and every_swing
                             and distance >= 0.9 * planned_distance),
    }

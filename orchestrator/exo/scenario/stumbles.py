"""Stumbles measured from the physics: unplanned lifts, crouch, lateral drift, joint stops,
and the ``clean_walk`` verdict.

All rules read the exact plant values (:func:`orchestrator.exo.scenario.metrics.exact_view`
has replaced measured columns by their ``*_true`` twins) and compare them with the plan.

Rules
-----
*Clear* foot
    Its vertical force is below :data:`CLEAR_FRACTION` of the measured body weight: the
    foot is off the ground (a dragging toe or an unweighted heel still carries more).
*Swing window* of a planned swing
    From the planned lift-off to the first measured touchdown after it
    (:func:`~orchestrator.exo.scenario.walk_metrics.touchdowns`), or to the planned
    touchdown when none is measured before the next planned lift-off. A late touchdown
    lengthens the window, an early one shortens it: the foot is a stance foot again from
    the sample it landed.
Unplanned lift
    A run of clear samples of one foot whose clear time outside that foot's swing windows
    is at least :data:`MIN_LIFT_S`: a hop, a bounce after landing, a stance foot lifted by
    a push (each run counts once).
Pelvis height fraction
    Pelvis origin height above the lower ankle divided by the plan's at the same time
    (both ankles' heights, so stairs and swings cancel out); its minimum over the run.
Lateral drift
    Pelvis y travelled (last − first sample) minus the plan's hip y travel over the same
    times [m], + = to the left.
Joint-stop time
    Time during which at least one joint is within :data:`JOINT_STOP_TOL` of (or beyond)
    its ``q_min`` or ``q_max`` (:class:`plant_fmu.params.ExoParams`); each sample counts
    the interval to the next one (sample and hold).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "CLEAN_LANDING_M",
    "CLEAN_PELVIS_FRACTION",
    "CLEAR_FRACTION",
    "JOINT_STOP_TOL",
    "MIN_LIFT_S",
    "clean_walk",
    "clear_runs",
    "joint_limit_time",
    "pelvis_height_fraction",
    "planned_swings",
    "swing_windows",
    "unplanned_lifts",
]

CLEAR_FRACTION = 0.01
"""A foot carrying less than this fraction of the body weight is off the ground [-]."""

MIN_LIFT_S = 0.03
"""Shortest clear time outside the swing windows that is an unplanned lift [s]."""

CLEAN_LANDING_M = 0.05
"""Largest landing error of a clean walk [m]."""

CLEAN_PELVIS_FRACTION = 0.85
"""Lowest pelvis height fraction of a clean walk [-]."""

JOINT_STOP_TOL = 1e-3
"""A joint within this distance of its limit is on its stop [rad]."""


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """``(start, stop)`` sample indices (stop exclusive) of the True runs of ``mask``."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1).tolist(), np.flatnonzero(edges == -1).tolist()))


def _holds(t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Per sample the time to the next one [s] (0 for the last): sample-and-hold weights."""
    return np.append(np.diff(t), 0.0) if len(t) else np.zeros(0)


def clear_runs(F_z: NDArray[np.float64], weight: float) -> list[tuple[int, int]]:
    """Runs ``(start, stop)`` (stop exclusive) of samples where the foot is clear, i.e.
    ``F_z < CLEAR_FRACTION · weight`` [N]; none when ``weight <= 0``."""
    if weight <= 0.0:
        return []
    return _runs(np.asarray(F_z) < CLEAR_FRACTION * weight)


def planned_swings(plan_t: NDArray[np.float64], stance: NDArray[np.bool_]
                   ) -> list[tuple[float, float]]:
    """Planned swings of one foot: ``(lift-off, touchdown)`` times [s] of the runs where
    its plan stance flag is False (``plan_t`` (M,) [s], ``stance`` (M,) bool)."""
    last = len(plan_t) - 1
    return [(float(plan_t[a]), float(plan_t[min(b, last)])) for a, b in _runs(~stance)]


def swing_windows(swings: Sequence[tuple[float, float]], touchdown_times: Sequence[float]
                  ) -> list[tuple[float, float]]:
    """The swing windows (module docstring) of one foot [s]: each planned swing
    ``(t_off, t_on)`` ends at the first measured touchdown after ``t_off`` and before the
    next planned lift-off, else at ``t_on``."""
    out = []
    for i, (t_off, t_on) in enumerate(swings):
        t_next = swings[i + 1][0] if i + 1 < len(swings) else np.inf
        landed = [td for td in touchdown_times if t_off < td < t_next]
        out.append((t_off, landed[0] if landed else t_on))
    return out


def unplanned_lifts(t: NDArray[np.float64], F_z: NDArray[np.float64], weight: float,
                    windows: Sequence[tuple[float, float]]) -> list[float]:
    """Unplanned lifts of one foot (module docstring).

    Parameters
    ----------
    t, F_z, weight : (N,) ndarray, (N,) ndarray, float
        Sample times [s], the foot's vertical ground force [N] and the body weight [N], as
        for :func:`~orchestrator.exo.scenario.walk_metrics.touchdowns`.
    windows : sequence of (float, float)
        The foot's swing windows [s] (:func:`swing_windows`).

    Returns
    -------
    list of float
        Per unplanned lift its clear time outside the swing windows [s], in time order.
    """
    hold = _holds(t)
    in_swing = np.zeros(len(t), dtype=bool)
    for a, b in windows:
        in_swing |= (t >= a) & (t < b)
    out = []
    for a, b in clear_runs(F_z, weight):
        outside = float(np.sum(hold[a:b][~in_swing[a:b]]))
        if outside >= MIN_LIFT_S - 1e-9:
            out.append(outside)
    return out


def pelvis_height_fraction(t: NDArray[np.float64], pelvis_z: NDArray[np.float64],
                           ankle_z: NDArray[np.float64], plan: Any) -> float:
    """Lowest pelvis height fraction (module docstring) [-].

    ``pelvis_z`` (N,) [m] measured pelvis origin height, ``ankle_z`` (N, 2) [m] measured
    right and left ankle heights, ``plan`` a :class:`controller.gait.GaitPlan`.
    """
    plan_h = plan.hip[:, 2] - np.minimum(plan.ankle_right[:, 2], plan.ankle_left[:, 2])
    nominal = np.interp(t, plan.t, plan_h)
    return float(np.min((pelvis_z - ankle_z.min(axis=1)) / nominal))


def joint_limit_time(t: NDArray[np.float64], q: NDArray[np.float64],
                     q_min: Sequence[float], q_max: Sequence[float]) -> float:
    """Time with at least one joint on its stop (module docstring) [s].

    ``t`` (N,) [s], ``q`` (N, n) exact joint angles [rad], ``q_min``/``q_max`` n limits [rad].
    """
    lo = np.asarray(q_min, dtype=float) + JOINT_STOP_TOL
    hi = np.asarray(q_max, dtype=float) - JOINT_STOP_TOL
    on_stop = np.any((q <= lo) | (q >= hi), axis=1)
    return float(np.sum(_holds(t)[on_stop]))


def clean_walk(walk: dict[str, Any], joint_limit_time_s: float | None) -> bool | None:
    """``walk_success`` and no stumble: no unplanned lift, no extra touchdown, every landing
    within :data:`CLEAN_LANDING_M` of the aimed footprint, pelvis height fraction never below
    :data:`CLEAN_PELVIS_FRACTION`, no time on a joint stop; ``None`` when ``walk_success``
    is (no plan). A missing input counts against (``None`` is not clean).

    ``walk`` holds the keys of :func:`~orchestrator.exo.scenario.walk_metrics.walk_metrics`.
    """
    if walk.get("walk_success") is None:
        return None
    landing = walk.get("landing_error_max_m")
    height = walk.get("min_pelvis_height_fraction")
    return bool(walk["walk_success"] and walk.get("unplanned_lifts") == 0
                and walk.get("extra_touchdowns") == 0
                and landing is not None and landing <= CLEAN_LANDING_M
                and height is not None and height >= CLEAN_PELVIS_FRACTION
                and joint_limit_time_s == 0.0)

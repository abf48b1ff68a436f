"""The one cost of ``exocosim tune``, the same for every law.

Per walk, from its ``summary.json``:

.. math::

    J_w = \\bar e + w_\\tau\\,\\overline{\\tau_{rms}/\\tau_{max}}
          + P\\,[\\text{not walk\\_success}]\\,(2 - f)

with :math:`\\bar e` the mean over joints 1…10 of the RMS tracking error [rad] (against the
planned reference), the torque term the mean over joints of RMS torque / torque limit
(:data:`W_TAU` [rad] per unit), :data:`PENALTY` [rad] and :math:`f \\in [0, 1]` the fraction
of the planned distance the pelvis walked (a walk that fails later costs less than one that
fails early). A walk that could not be run costs :data:`FAILED_COST`. A candidate's cost is
the mean of :math:`J_w` over the training walks.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["FAILED_COST", "PENALTY", "W_TAU", "trial_cost", "walk_cost", "walk_succeeded"]

W_TAU = 0.01
"""Weight of the torque term [rad per unit of RMS torque / limit]."""

PENALTY = 1.0
"""Penalty of a walk that did not succeed [rad] (≫ any walking error, ~0.01 rad)."""

FAILED_COST = 3.0 * PENALTY
"""Cost of a walk that produced no summary (could not be built or crashed) [rad]."""


def walk_succeeded(summary: Mapping[str, Any]) -> bool:
    """``walk_success`` (or, for a scenario without a gait, ran to its end without a fall)."""
    ok = summary.get("walk_success")
    if ok is None:
        return summary.get("status") == "completed" and not summary.get("fallen")
    return bool(ok)


def walk_cost(summary: Mapping[str, Any] | None, tau_max: Sequence[float]) -> float:
    """:math:`J_w` of one walk [rad] (see the module docstring)."""
    if not summary:
        return FAILED_COST
    errs = summary.get("rms_error_rad") or []
    torques = summary.get("rms_torque_Nm") or []
    if not errs or any(v is None or not math.isfinite(v) for v in errs):
        return FAILED_COST
    e = float(np.mean(errs))
    tau = float(np.mean([t / m for t, m in zip(torques, tau_max)])) if torques else 0.0
    cost = e + W_TAU * tau
    if not walk_succeeded(summary):
        walked = summary.get("distance_walked_m")
        planned = summary.get("planned_distance_m")
        frac = (min(1.0, max(0.0, float(walked) / float(planned)))
                if walked is not None and planned else 0.0)
        cost += PENALTY * (2.0 - frac)
    return float(cost)


def trial_cost(summaries: Sequence[Mapping[str, Any] | None],
               tau_max: Sequence[float]) -> float:
    """A candidate's cost: the mean :func:`walk_cost` over its training walks [rad]."""
    return float(np.mean([walk_cost(s, tau_max) for s in summaries]))

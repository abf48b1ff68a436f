"""The optimiser's objective evaluated independently, through the full gait planner.

:class:`controller.gait.optimize.GaitCost` precomputes the ankle paths, support polygons
and polygon edges once and re-evaluates only the hip spline, the IK and the ZMP. This
module evaluates the same objective the way a user would check an optimum: plan the whole
gait with :func:`controller.gait.planner.plan_gait` on the ``dt_opt`` grid and take its
``J``, margins and joint angles,

.. math::

    J + \\text{penalty}\\,\\Big(\\sum_k \\max(0, m_{min} - m_k)^2
        + \\sum_{k \\in DS} \\max(0, d_{min} - d_k)^2
        + \\sum_{k, i} \\text{excess}_{k,i}^2\\Big)

(``d_k`` = in double support, the ZMP's lateral distance from the nearer foot's ankle line,
taken here from the plan's ZMP and ankle arrays;
``excess`` = how far ``q`` leaves ``[q_min, q_max]`` [rad]; :class:`GaitCost` sums it over
the samples at ``t - h, t, t + h`` and divides by 3, which agrees when no joint leaves its
limits, as at every optimum checked here).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from controller.gait.config import GaitConfig
from controller.gait.planner import plan_gait
from plant_fmu.params import ExoParams

__all__ = ["planned_objective"]


def planned_objective(config: GaitConfig, params: ExoParams, x: Mapping[str, float], *,
                      penalty: float, min_margin: float = 0.02,
                      min_ds_margin: float = 0.02) -> tuple[float, float]:
    """``(J [m²], penalised objective)`` of ``config`` with the parameters ``x`` [m] set,
    from :func:`plan_gait` sampled every ``config.dt_opt``."""
    plan = plan_gait(config.replace(dt=config.dt_opt, **x), params)
    q_min, q_max = np.asarray(params.q_min), np.asarray(params.q_max)
    over = np.maximum(0.0, plan.q - q_max) + np.maximum(0.0, q_min - plan.q)
    short = np.maximum(0.0, min_margin - plan.margin)
    both = plan.stance_flags[:, 0] & plan.stance_flags[:, 1]
    y = plan.zmp[both, 1]
    d = np.minimum(y - plan.ankle_right[both, 1], plan.ankle_left[both, 1] - y)
    short_ds = np.maximum(0.0, min_ds_margin - d)
    return plan.J, plan.J + penalty * float(np.sum(short * short) + np.sum(short_ds * short_ds)
                                            + np.sum(over * over))

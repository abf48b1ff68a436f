"""ZMP gait planner (paper §3): kinematics, splines, multi-mass ZMP, optimisation.

Public API (stable)
-------------------
- :class:`GaitConfig` (frozen, kw-only; ``GaitConfig.from_mapping(m, where="gait")``),
  :func:`load_gait_config` (TOML ``[gait]`` table), :func:`default_config` (per terrain).
- :func:`plan_gait` ``(config, params=ExoParams()) -> GaitPlan`` — see
  :mod:`controller.gait.planner` for every array, its shape and unit.
- :mod:`controller.gait.zmp`: :func:`multimass_zmp`, :func:`support_polygon`,
  :func:`signed_margin`, :func:`cost_J`, :func:`cost_weights`.
- :mod:`controller.gait.kinematics`: :func:`leg_ik` (Eq. 2-3), :func:`segment_coms`.
- :mod:`controller.gait.optimize`: :func:`optimize_gait` (differential evolution).
"""

from controller.gait.config import TERRAINS, GaitConfig, load_gait_config
from controller.gait.defaults import default_config
from controller.gait.kinematics import leg_ik, segment_coms, segment_masses
from controller.gait.optimize import PAPER_OPTIMUM, optimize_gait
from controller.gait.planner import Footstep, GaitPlan, plan_gait
from controller.gait.zmp import cost_J, cost_weights, multimass_zmp, signed_margin, support_polygon

__all__ = [
    "PAPER_OPTIMUM",
    "TERRAINS",
    "Footstep",
    "GaitConfig",
    "GaitPlan",
    "cost_J",
    "cost_weights",
    "default_config",
    "leg_ik",
    "load_gait_config",
    "multimass_zmp",
    "optimize_gait",
    "plan_gait",
    "segment_coms",
    "segment_masses",
    "signed_margin",
    "support_polygon",
]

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

from controller._lazy import lazy_getattr

_WHERE = {
    **dict.fromkeys(("TERRAINS", "GaitConfig", "load_gait_config"), "controller.gait.config"),
    "default_config": "controller.gait.defaults",
    **dict.fromkeys(("leg_ik", "segment_coms", "segment_masses"), "controller.gait.kinematics"),
    **dict.fromkeys(("PAPER_OPTIMUM", "optimize_gait"), "controller.gait.optimize"),
    **dict.fromkeys(("Footstep", "GaitPlan", "plan_gait"), "controller.gait.planner"),
    **dict.fromkeys(("cost_J", "cost_weights", "multimass_zmp", "signed_margin",
                     "support_polygon"), "controller.gait.zmp"),
}
"""Where each public name lives; imported on first use (PEP 562: planning a gait does not
load scipy.optimize)."""

__getattr__ = lazy_getattr(__name__, globals(), _WHERE)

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


def __dir__() -> list[str]:
    return sorted(__all__)

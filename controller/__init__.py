"""Controllers (paper §4: PID, TDE-iPID, TDE-iPIDESMC) and the gait planner (§3, in ``gait``).

May import the plant's *nominal* model (:mod:`plant_fmu.params`, :mod:`plant_fmu.kinematics`),
never DART state.

Public API
----------
- :class:`JointController` protocol: ``reset()``, ``step(t, y, dy, ddy, y_ref, dy_ref,
  ddy_ref) -> u`` with ``(n_joints,)`` arrays [rad, rad/s, rad/s², N·m].
- Laws: :class:`PIDController`, :class:`TDEiPIDController`, :class:`TDEiPIDESMCController`
  built from :class:`PIDConfig`, :class:`TDEiPIDConfig`, :class:`TDEiPIDESMCConfig`.
- :func:`make_controller` (``"pid"``, ``"tde-ipid"``, ``"tde-ipidesmc"``) with the default
  tuning of ``controller/tuning.toml``; :func:`min_joint_inertia`, :func:`alpha_from_model`.
"""

from controller._lazy import lazy_getattr

_WHERE = {
    "PIDConfig": "controller.config", "TDEiPIDConfig": "controller.config",
    "TDEiPIDESMCConfig": "controller.config", "KINDS": "controller.kinds",
    "OVERRIDE_KEYS": "controller.factory", "make_config": "controller.factory",
    "make_controller": "controller.factory", "alpha_from_model": "controller.nominal",
    "min_joint_inertia": "controller.nominal", "swing_inertia": "controller.nominal",
    "PIDController": "controller.pid", "JointController": "controller.protocol",
    "TDEiPIDController": "controller.tde_ipid",
    "TDEiPIDESMCController": "controller.tde_ipidesmc", "sat": "controller.tde_ipidesmc",
}
"""Where each public name lives; imported on first use (PEP 562)."""

__getattr__ = lazy_getattr(__name__, globals(), _WHERE)

__all__ = [
    "KINDS",
    "OVERRIDE_KEYS",
    "JointController",
    "PIDConfig",
    "PIDController",
    "TDEiPIDConfig",
    "TDEiPIDController",
    "TDEiPIDESMCConfig",
    "TDEiPIDESMCController",
    "alpha_from_model",
    "make_config",
    "make_controller",
    "min_joint_inertia",
    "sat",
    "swing_inertia",
]


def __dir__() -> list[str]:
    return sorted(__all__)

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

from controller.config import PIDConfig, TDEiPIDConfig, TDEiPIDESMCConfig
from controller.factory import KINDS, OVERRIDE_KEYS, make_config, make_controller
from controller.nominal import alpha_from_model, min_joint_inertia, swing_inertia
from controller.pid import PIDController
from controller.protocol import JointController
from controller.tde_ipid import TDEiPIDController
from controller.tde_ipidesmc import TDEiPIDESMCController, sat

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

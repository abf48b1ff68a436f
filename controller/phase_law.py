"""A joint controller whose nominal inertia follows the gait phase (:mod:`controller.phase_alpha`).

:class:`PhaseScheduledLaw` wraps one of the three laws and, before each sample, sets the
M̄ of that sample: TDE laws through ``set_alpha(1/M̄)``, PID through
``set_gain_scale(M̄/M̄_config)`` (its torque gains are M̄ × the error-dynamics gains). It
implements :class:`controller.JointController`, so it drops into the controller block.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller.errors import ConfigError
from controller.phase_alpha import PhaseAlpha
from controller.pid import PIDController
from controller.tde_ipid import TDEiPIDController
from controller.tde_ipidesmc import TDEiPIDESMCController

__all__ = ["PhaseScheduledLaw"]


class PhaseScheduledLaw:
    """Phase-dependent α / gains around a law.

    Parameters
    ----------
    law : PIDController | TDEiPIDController | TDEiPIDESMCController
    schedule : PhaseAlpha
        Per-sample nominal inertia; sample ``k = round((t - t0)/dt_schedule)``.
    mbar_config : (n,) array_like [kg·m²]
        The M̄ the law's configuration was built with (PID: its gains are M̄_config × the
        error-dynamics gains).
    t0 : float
        Time of the schedule's sample 0 [s].
    dt_schedule : float, optional
        Sample spacing of the schedule [s] (default: the law's ``dt``).
    """

    def __init__(self, law: PIDController | TDEiPIDController | TDEiPIDESMCController,
                 schedule: PhaseAlpha, mbar_config: ArrayLike, t0: float = 0.0,
                 dt_schedule: float | None = None) -> None:
        if not isinstance(law, (PIDController, TDEiPIDController, TDEiPIDESMCController)):
            raise ConfigError("controller.type", f"no phase schedule for {type(law).__name__}")
        self.law = law
        self.schedule = schedule
        self.mbar_config = np.asarray(mbar_config, dtype=float)
        if self.mbar_config.shape != (law.n_joints,) or not np.all(self.mbar_config > 0):
            raise ConfigError("phase_alpha.mbar_config",
                              f"must be {law.n_joints} positive numbers [kg·m²]")
        self.t0 = float(t0)
        self.dt: float = law.dt
        self.dt_schedule = float(dt_schedule) if dt_schedule is not None else law.dt
        if not self.dt_schedule > 0.0:
            raise ConfigError("phase_alpha.dt_schedule", f"must be > 0, got {dt_schedule!r}")
        self.n_joints: int = law.n_joints
        self.config = law.config

    def reset(self) -> None:
        """Reset the law (its memory) and restore the configured M̄."""
        self.law.reset()
        self._apply(self.mbar_config)

    def _apply(self, mbar: NDArray[np.float64]) -> None:
        if isinstance(self.law, PIDController):
            self.law.set_gain_scale(mbar / self.mbar_config)
        else:
            self.law.set_alpha(1.0 / mbar)

    def step(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike, y_ref: ArrayLike,
             dy_ref: ArrayLike, ddy_ref: ArrayLike) -> NDArray[np.float64]:
        """Set this sample's M̄, then the law's torque [N·m] (see the wrapped law)."""
        k = round((float(t) - self.t0) / self.dt_schedule) if np.isfinite(t) else 0
        self._apply(self.schedule.mbar(k))
        return self.law.step(t, y, dy, ddy, y_ref, dy_ref, ddy_ref)

    @property
    def u_last(self) -> NDArray[np.float64]:
        """Last applied torque [N·m]."""
        return self.law.u_last

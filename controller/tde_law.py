"""Common part of the two TDE laws: error gains, α, the delay line, a run-time α switch."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._base import LawBase
from controller._checks import check_joint_array
from controller.config import TDEiPIDConfig
from controller.errors import ControllerError
from controller.tde import TimeDelayEstimator

__all__ = ["TDELawBase"]


class TDELawBase(LawBase):
    """Base of :class:`~controller.TDEiPIDController` and
    :class:`~controller.TDEiPIDESMCController`.

    Holds the iPID error gains (``Kp`` [1/s²], ``Ki`` [1/s³], ``Kd`` [1/s]), α
    [rad/(s²·N·m)] and the :class:`~controller.tde.TimeDelayEstimator`
    (F̂ = ÿ(t−ε) − α u(t−ε), Eq. 23, fed the applied torque).
    """

    _uses_ddy = True

    def __init__(self, config: TDEiPIDConfig) -> None:
        self._Kp = np.asarray(config.Kp, dtype=float)
        self._Ki = np.asarray(config.Ki, dtype=float)
        self._Kd = np.asarray(config.Kd, dtype=float)
        self._alpha = np.asarray(config.alpha, dtype=float)
        self._tde = TimeDelayEstimator(self._alpha, config.eps_steps, config.dt,
                                       config.estimate_ddy)
        self._uses_ddy = not config.estimate_ddy
        self._compiled = not config.estimate_ddy  # the kernels read the measured ddy
        super().__init__(config)

    @property
    def F_hat(self) -> NDArray[np.float64]:
        """Last time-delay estimate F̂ [rad/s²] (a copy)."""
        return self._tde.F_hat.copy()

    def set_alpha(self, alpha: ArrayLike) -> None:
        """Change α per joint at run time [rad/(s²·N·m)] (e.g. stance vs swing M̄ = 1/α).

        The delay line keeps the applied torques, so the next torque is
        ``u_{k-1} + (1/α_new)(ÿ_d - ÿ_k + …)``: α only scales the increment and ``u`` has no
        jump from the switch itself (an unchanged torque when the increment is zero).
        """
        t = self._t_last if self._t_last is not None else 0.0
        a = check_joint_array("alpha", alpha, self.n_joints, t)
        if not np.all(a > 0.0):
            j = int(np.flatnonzero(~(a > 0.0))[0])
            raise ControllerError(f"alpha[{j + 1}] = {float(a[j])!r} must be > 0",
                                  time=t, joint=j + 1)
        self._alpha = a.copy()
        self._tde.alpha = self._alpha
        self._G = None  # the compiled law's gains: rebuilt at the next step

    @property
    def alpha(self) -> NDArray[np.float64]:
        """Current α per joint [rad/(s²·N·m)] (a copy)."""
        return self._alpha.copy()

    def _reset_law(self) -> None:
        self._tde.reset()

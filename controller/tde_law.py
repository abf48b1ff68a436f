"""Common part of the two TDE laws: error gains, α, the delay line, a run-time α switch."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller._base import LawBase
from controller.config import TDEiPIDConfig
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

    @property
    def alpha(self) -> NDArray[np.float64]:
        """Current α per joint [rad/(s²·N·m)] (a copy)."""
        return self._alpha.copy()

    def _reset_law(self) -> None:
        self._tde.reset()

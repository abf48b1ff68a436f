"""TDE-iPID, paper Eq. (20)-(24): ultra-local model, time-delay estimate, iPID."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._base import Inputs, LawBase
from controller._checks import check_joint_array
from controller.config import TDEiPIDConfig
from controller.errors import ControllerError
from controller.tde import TimeDelayEstimator

__all__ = ["TDEiPIDController"]


class TDEiPIDController(LawBase):
    """Model-free TDE-iPID per joint (ν = 2), Eq. (24).

    .. math::

        u(t) = -\\frac{\\hat F(t) - \\ddot y_d(t) - \\left(K_p e + K_I\\int e + K_D\\dot e
        \\right)}{\\alpha},
        \\qquad \\hat F(t) = \\ddot y(t-\\varepsilon) - \\alpha u(t-\\varepsilon)

    On a plant that is :math:`\\ddot y = F + \\alpha u` the error obeys Eq. (22),
    :math:`\\ddot e + K_D\\dot e + K_p e + K_I\\int e = F - \\hat F`. The torque is clipped
    to ±tau_max and the *applied* torque enters the delay line (:mod:`controller.tde`);
    the integral uses conditional-integration anti-windup.

    Parameters
    ----------
    config : TDEiPIDConfig
        Error-dynamics gains (``Kp`` [1/s²], ``Ki`` [1/s³], ``Kd`` [1/s]) and α.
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
        a = check_joint_array("alpha", alpha, self.n_joints,
                              self._t_last if self._t_last is not None else 0.0)
        if not np.all(a > 0.0):
            j = int(np.flatnonzero(~(a > 0.0))[0])
            raise ControllerError(f"alpha[{j + 1}] = {float(a[j])!r} must be > 0",
                                  time=self._t_last if self._t_last is not None else 0.0,
                                  joint=j + 1)
        self._alpha = a.copy()
        self._tde.alpha = self._alpha

    @property
    def alpha(self) -> NDArray[np.float64]:
        """Current α per joint [rad/(s²·N·m)] (a copy)."""
        return self._alpha.copy()

    def _reset_law(self) -> None:
        self._tde.reset()

    def _law(self, inp: Inputs) -> NDArray[np.float64]:
        e, de = inp.e, inp.de
        F_hat = self._tde.estimate(inp.ddy, inp.dy)
        base = -F_hat + inp.ddy_ref + self._Kp * e + self._Kd * de  # [rad/s²]

        def torque(integral: NDArray[np.float64]) -> NDArray[np.float64]:
            return (base + self._Ki * integral) / self._alpha

        u = self._saturate(self._update_integral(e, torque))
        self._tde.record(u)
        return u

"""TDE-iPID, paper Eq. (20)-(24): ultra-local model, time-delay estimate, iPID."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller._base import Inputs
from controller._law_kernels import tde_ipid_step
from controller.tde_law import TDELawBase

__all__ = ["TDEiPIDController"]


class TDEiPIDController(TDELawBase):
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

    def _kernel_step(self, y: NDArray[np.float64], dy: NDArray[np.float64],
                     ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
                     dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64]
                     ) -> NDArray[np.float64]:
        d = self._tde
        return tde_ipid_step(y, dy, ddy, y_ref, dy_ref, ddy_ref, self._G, self.dt,
                             self._integral, d.acc_line, d.tau_line, d.meta, d.F_hat, d.acc)

    def _law(self, inp: Inputs) -> NDArray[np.float64]:
        e, de = inp.e, inp.de
        F_hat = self._tde.estimate(inp.ddy, inp.dy)
        base = -F_hat + inp.ddy_ref + self._Kp * e + self._Kd * de  # [rad/s²]

        def torque(integral: NDArray[np.float64]) -> NDArray[np.float64]:
            return (base + self._Ki * integral) / self._alpha

        u = self._saturate(self._update_integral(e, torque))
        self._tde.record(u)
        return u

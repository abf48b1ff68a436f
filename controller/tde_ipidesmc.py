"""TDE-iPIDESMC, paper Eq. (26), (29), (31), (33)-(34) with the saturation of Eq. (39)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._base import Inputs
from controller._law_kernels import tde_ipidesmc_step
from controller.config import TDEiPIDESMCConfig
from controller.tde_law import TDELawBase

__all__ = ["TDEiPIDESMCController", "sat"]


def sat(s: ArrayLike, delta: ArrayLike) -> NDArray[np.float64]:
    """Saturation of Eq. (39): 1 above Δ, s/Δ inside the boundary layer, -1 below -Δ.

    Parameters
    ----------
    s : array_like [rad/s]
        Sliding variable.
    delta : array_like [rad/s]
        Boundary layer Δ (> 0).

    Returns
    -------
    ndarray [-]
    """
    return np.minimum(np.maximum(np.asarray(s, dtype=float) / np.asarray(delta, dtype=float),
                                 -1.0), 1.0)


class TDEiPIDESMCController(TDELawBase):
    """TDE-iPID plus equivalent sliding-mode control, in the paper's composed form.

    .. math::

        u &= -\\frac{\\hat F - \\ddot y_d - u_{PID}}{\\alpha} + u_{smc}
             \\quad (26), \\qquad u_{PID} = K_p e + K_I\\int e + K_D\\dot e \\\\
        s &= c e + \\dot e \\quad (29) \\\\
        u_{eq} &= \\frac{c\\dot e - u_{PID}}{\\alpha} \\quad (31), \\qquad
        u_{sw} = \\frac{E + \\eta}{\\alpha}\\operatorname{sat}(s) \\quad (33, 39) \\\\
        u_{smc} &= u_{eq} + u_{sw} \\quad (34)

    Algebraically this equals Eq. (38),
    :math:`u = -(\\hat F - \\ddot y_d)/\\alpha + c\\dot e/\\alpha + (E+\\eta)\\,\\mathrm{sat}(s)/\\alpha`
    (the iPID terms cancel against :math:`u_{eq}`), and on :math:`\\ddot y = F + \\alpha u`
    the surface obeys :math:`\\dot s = -(E+\\eta)\\,\\mathrm{sat}(s) - e_{est}`, Eq. (35).
    Saturation, delay line and anti-windup as :class:`~controller.TDEiPIDController`.

    Parameters
    ----------
    config : TDEiPIDESMCConfig
    """

    def __init__(self, config: TDEiPIDESMCConfig) -> None:
        self._c = np.asarray(config.c, dtype=float)
        self._K = np.asarray(config.K, dtype=float)
        self._delta = np.asarray(config.delta, dtype=float)
        self.s: NDArray[np.float64] = np.zeros(config.n_joints)
        super().__init__(config)

    def _reset_law(self) -> None:
        super()._reset_law()
        self.s = np.zeros(self.n_joints)

    def _kernel_step(self, y: NDArray[np.float64], dy: NDArray[np.float64],
                     ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
                     dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64]
                     ) -> NDArray[np.float64]:
        d = self._tde
        return tde_ipidesmc_step(y, dy, ddy, y_ref, dy_ref, ddy_ref, self._G, self.dt,
                                 self._integral, d.acc_line, d.tau_line, d.meta, d.F_hat,
                                 d.acc, self.s)

    def _law(self, inp: Inputs) -> NDArray[np.float64]:
        e, de = inp.e, inp.de
        a = self._alpha
        F_hat = self._tde.estimate(inp.ddy, inp.dy)
        s = self._c * e + de  # Eq. (29) [rad/s]
        u_sw = self._K * sat(s, self._delta) / a  # Eq. (33) with (39) [N·m]
        pd = self._Kp * e + self._Kd * de  # [rad/s²]

        def torque(integral: NDArray[np.float64]) -> NDArray[np.float64]:
            u_pid = pd + self._Ki * integral  # [rad/s²]
            u_tde = -(F_hat - inp.ddy_ref - u_pid) / a  # first term of Eq. (26)
            u_eq = (self._c * de - u_pid) / a  # Eq. (31)
            return u_tde + (u_eq + u_sw)  # Eq. (26) with (34)

        u = self._saturate(self._update_integral(e, torque))
        self.s = s
        self._tde.record(u)
        return u

"""TDE-iPIDESMC, paper Eq. (26), (29), (31), (33)-(34) with the saturation of Eq. (39)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._law_kernels import TDE_IPIDESMC
from controller.tde import TDELawBase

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

    _law_id = TDE_IPIDESMC

    @property
    def s(self) -> NDArray[np.float64]:
        """Sliding variable s = c e + ė of the last sample, Eq. (29) [rad/s] (a copy)."""
        return self._memory("s").copy()

"""Time-delay estimation of the ultra-local model's unknown part F, Eq. (23).

.. math::

    \\hat F(t) = F(t-\\varepsilon) = \\ddot y(t-\\varepsilon) - \\alpha\\,u(t-\\varepsilon)

Sampled-data reading (ε = m·dt, torque held over each period): ``u(t - ε)`` is the torque
applied at sample ``k - m``, and ``ÿ(t - ε)`` the acceleration that torque produced, i.e.
the acceleration reported at the next sample ``k - m + 1`` (a plant like DART reports at
``t_k`` the acceleration of the step just taken). For ``m = 1`` this pairs the current
``ddy`` with the previous torque, which is classic time-delay control (Hsia & Gao 1990).
Before ``m`` samples exist, the missing torques count as 0 and the missing accelerations
as the first one. With ``estimate_ddy`` the acceleration is the backward difference
``(dy_k - dy_{k-1})/dt`` (0 at the first sample).

The delay line is part of the law's memory and is advanced by the compiled law
(:func:`controller._law_kernels.law_step`); :class:`TDELawBase` holds it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller._base import LawBase

__all__ = ["TDELawBase"]


class TDELawBase(LawBase):
    """Base of :class:`~controller.TDEiPIDController` and
    :class:`~controller.TDEiPIDESMCController`.

    Holds the iPID error gains (``Kp`` [1/s²], ``Ki`` [1/s³], ``Kd`` [1/s]), α
    [rad/(s²·N·m)] and the delay line of F̂ = ÿ(t−ε) − α u(t−ε) (Eq. 23, fed the applied
    torque).
    """

    @property
    def F_hat(self) -> NDArray[np.float64]:
        """Last time-delay estimate F̂ [rad/s²] (a copy)."""
        return self._memory("F_hat").copy()

    @property
    def alpha(self) -> NDArray[np.float64]:
        """Current α per joint [rad/(s²·N·m)] (a copy)."""
        return self._gain("alpha")

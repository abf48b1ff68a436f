"""TDE-iPID, paper Eq. (20)-(24): ultra-local model, time-delay estimate, iPID."""

from __future__ import annotations

from controller._law_kernels import TDE_IPID
from controller.tde import TDELawBase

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

    _law_id = TDE_IPID

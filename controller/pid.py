"""Classic joint PID, the paper's baseline (§4, compared against in §5)."""

from __future__ import annotations

from controller._base import LawBase
from controller._law_kernels import PID

__all__ = ["PIDController"]


class PIDController(LawBase):
    """Decoupled PID per joint with torque saturation and conditional-integration anti-windup.

    .. math::

        u = \\operatorname{sat}_{\\tau_{max}}\\left(K_p e + K_I \\int e\\,dt + K_D \\dot e\\right),
        \\qquad e = y_d - y,\\ \\dot e = \\dot y_d - \\dot y

    The integral advances by ``e·dt`` per sample and is frozen on a joint whose output is
    saturated in the direction the integral pushes. ``ddy`` and ``ddy_ref`` are checked for
    shape only (the law does not use accelerations).

    Parameters
    ----------
    config : PIDConfig
        Gains in torque units (``Kp`` [N·m/rad], ``Ki`` [N·m/(rad·s)], ``Kd`` [N·m·s/rad]).
    """

    _law_id = PID

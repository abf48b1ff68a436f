"""Capture-point (DCM) step adjustment: where the swing foot must land to absorb a push.

Linear inverted pendulum at CoM height ``z_c``, ω = sqrt(g / z_c) [1/s]. The divergent
component of motion (DCM, the instantaneous capture point; Englsberger et al. 2015)

.. math:: \\xi = c + \\dot c / \\omega, \\qquad \\dot \\xi = \\omega (\\xi - p)

runs away from the CoP ``p``. Its error against the walking reference, ``e = ξ - ξ_ref``,
obeys ``ė = ω (e - δp)`` with ``δp = p - p_ref`` the CoP's offset from the reference ZMP.
The ankles can move the CoP only inside the stance sole, ``b_lo ≤ δp ≤ b_hi`` (``b_lo ≤ 0
≤ b_hi``, the room from the reference ZMP to the sole's edges): an error inside that room
is the ankles' to remove, the rest grows as ``exp(ω t)`` up to the touchdown ``T_rem``
seconds ahead. Moving the next footprint by that predicted excess (Khadiv et al. 2016;
``T_rem`` the time left in the step)

.. math:: \\Delta = k_{step}\\,\\operatorname{dz}(e)\\,e^{\\omega T_{rem}}, \\qquad
          \\operatorname{dz}(e) = e - \\operatorname{clip}(e, b_{lo} - d, b_{hi} + d)

puts the new stance foot under the DCM error the old one could not hold, so the walk goes
on from there (``d`` a dead band [m], ``k_step`` a gain [-]). Each axis is treated on its
own. :func:`clamp_footstep` then keeps the aimed footprint reachable: at most
``max_length`` ahead of or behind the stance ankle, and sideways at least ``min_width``
(no crossing, no foot collision) and at most ``max_width`` from it, on the swing foot's own
side.

Compiled (``numba``) scalar functions: the stabiliser kernel calls them per sample, and
they run from Python as well. SI units.
"""

from __future__ import annotations

import math

from controller._jit import njit

__all__ = ["capture_offset", "clamp_footstep"]


@njit
def capture_offset(e: float, b_lo: float, b_hi: float, deadband: float, omega: float,
                   t_rem: float, gain: float) -> float:
    """Footstep displacement along one axis for a DCM error ``e`` (module docstring) [m].

    Parameters
    ----------
    e : float
        DCM error ``ξ - ξ_ref`` [m].
    b_lo, b_hi : float
        CoP room of the stance sole from the reference ZMP, ``b_lo ≤ 0 ≤ b_hi`` [m]
        (values of the wrong sign count as 0).
    deadband : float
        Extra error beyond the room that is left to the ankles [m] (≥ 0).
    omega : float
        LIPM natural frequency ω [1/s].
    t_rem : float
        Time left to the planned touchdown [s] (negative counts as 0).
    gain : float
        ``k_step`` [-].

    Returns
    -------
    float
        ``gain · dz(e) · exp(ω · t_rem)`` [m]; 0 while ``e`` is inside the room plus the
        dead band.
    """
    lo = (min(0.0, b_lo)) - deadband
    hi = (max(0.0, b_hi)) + deadband
    if e > hi:
        excess = e - hi
    elif e < lo:
        excess = e - lo
    else:
        return 0.0
    t = max(0.0, t_rem)
    return gain * excess * math.exp(omega * t)


@njit
def clamp_footstep(dx: float, dy: float, side: int, max_length: float, min_width: float,
                   max_width: float) -> tuple[float, float]:
    """The aimed swing-ankle position relative to the stance ankle, kept reachable [m].

    Parameters
    ----------
    dx, dy : float
        Aimed swing ankle minus stance ankle, world x and y [m].
    side : int
        The swing foot: 0 right (it stays at ``dy ≤ -min_width``), 1 left (``dy ≥
        min_width``).
    max_length : float
        Largest ``|dx|`` [m].
    min_width, max_width : float
        Smallest and largest lateral distance between the ankles [m].

    Returns
    -------
    (float, float)
        ``(dx, dy)`` clipped: ``|dx| ≤ max_length`` and ``min_width ≤ s·dy ≤ max_width``
        with ``s = +1`` for the left foot, ``-1`` for the right.
    """
    x = dx
    if x > max_length:
        x = max_length
    elif x < -max_length:
        x = -max_length
    s = 1.0 if side == 1 else -1.0
    w = s * dy
    if w < min_width:
        w = min_width
    elif w > max_width:
        w = max_width
    return x, s * w

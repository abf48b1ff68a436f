"""Spline building blocks (scipy) and the paper's ankle via-points (Eq. 9-11, 19).

- :func:`clamped_cubic`: the paper's cubic spline with clamped (given-velocity) ends,
  C² inside (``scipy.interpolate.CubicSpline``).
- :func:`rest_to_rest`: an interpolating quintic B-spline with zero velocity **and**
  acceleration at both ends (``scipy.interpolate.make_interp_spline``, k = 5), so that a
  trajectory that rests before and after it is C² everywhere, the joins included. The
  planner uses it for every Cartesian trajectory (swing ankle, hip x/y/z).
- :func:`held`: evaluates a spline inside its knot range and holds its end values outside.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:  # scipy is imported where a spline is built (a reused plan needs none)
    from scipy.interpolate import BSpline, CubicSpline

__all__ = [
    "ankle_via_points_rigid",
    "ankle_via_points_toe_heel",
    "clamped_cubic",
    "held",
    "rest_to_rest",
]

Spline = Callable[..., NDArray[np.float64]]


def clamped_cubic(t: ArrayLike, y: ArrayLike, v0: float = 0.0, v1: float = 0.0) -> CubicSpline:
    """Cubic spline through ``(t, y)`` with end velocities ``v0``, ``v1`` (Eq. 11).

    Parameters
    ----------
    t : (K,) array_like [s]
        Strictly increasing knot times.
    y : (K,) array_like
        Values at the knots (any unit u).
    v0, v1 : float [u/s]
        First-derivative boundary conditions.
    """
    from scipy.interpolate import CubicSpline

    return CubicSpline(np.asarray(t, dtype=float), np.asarray(y, dtype=float),
                       bc_type=((1, v0), (1, v1)))


def rest_to_rest(t: ArrayLike, y: ArrayLike) -> BSpline:
    """Quintic interpolating spline through ``(t, y)``, zero velocity and acceleration at the ends.

    Parameters
    ----------
    t : (K,) array_like [s], K >= 2
        Strictly increasing knot times.
    y : (K,) array_like
        Values at the knots.

    Returns
    -------
    scipy.interpolate.BSpline
        C⁴ between the first and last knot; call ``s(t, nu)`` for the ``nu``-th derivative.
    """
    from scipy.interpolate import make_interp_spline

    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    zero = [(1, 0.0), (2, 0.0)]
    return make_interp_spline(t, y, k=5, bc_type=(zero, zero))


def held(spline: Spline, t0: float, t1: float, t: ArrayLike, nu: int = 0
         ) -> NDArray[np.float64]:
    """Evaluate ``spline`` (derivative ``nu``) on ``[t0, t1]`` and hold its ends outside.

    Outside the interval the value is the end value (``nu = 0``) or zero (``nu > 0``).
    """
    t = np.asarray(t, dtype=float)
    tc = np.clip(t, t0, t1)
    out = np.asarray(spline(tc, nu), dtype=float)
    if nu > 0:
        outside = (t < t0) | (t > t1)
        out = np.where(outside, 0.0, out)
    return out


def ankle_via_points_toe_heel(k: int, *, T_c: float, T_d: float, T_o: float, D_s: float,
                              L: float, H: float, l_ff: float, l_fb: float, l_fh: float,
                              q_s: float, q_e: float
                              ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                         NDArray[np.float64]]:
    """Knots of the toe-off / heel-strike ankle trajectory, Eq. (9)-(10), step ``k``.

    Written with the paper's ``D_s`` (the swing's length); the foot pitches by ``q_s`` at
    lift-off and ``q_e`` at heel strike [rad]. Returns ``(t, x_a, z_a)`` (5,) each,
    [s], [m], [m]; spline them with :func:`clamped_cubic` (zero end velocities, Eq. 11).
    """
    t = k * T_c + np.array([0.0, T_d, T_o, T_c, T_c + T_d])
    x = np.array([
        k * D_s,
        k * D_s + l_ff * (1 - math.cos(q_s)) + l_fh * math.sin(q_s),
        k * D_s + L,
        (k + 1) * D_s - l_fb * (1 - math.cos(q_e)) - l_fh * math.sin(q_e),
        (k + 1) * D_s,
    ])
    z = np.array([
        l_fh,
        l_fh * math.cos(q_s) + l_ff * math.sin(q_s),
        H,
        l_fh * math.cos(q_e) + l_fb * math.sin(q_e),
        l_fh,
    ])
    return t, x, z


def ankle_via_points_rigid(k: int, *, T_c: float, T_d: float, T_o: float, D_s: float,
                           L: float, H: float, l_fh: float
                           ) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                      NDArray[np.float64]]:
    """Knots of the rigid-sole ankle trajectory, Eq. (19) (``q_s = q_e = 0``), step ``k``.

    Returns ``(t, x_d, z_d)`` (5,) each [s], [m], [m], with the paper's ``D_s``. The knot
    pairs at ``kT_c, kT_c+T_d`` and ``(k+1)T_c, (k+1)T_c+T_d`` have equal values: the foot
    rests flat there. One cubic through all five would make the sole dip below the ground
    and slide, so the planner holds the foot still on those intervals and splines only the
    swing ``kT_c+T_d → kT_c+T_o → (k+1)T_c`` with :func:`rest_to_rest`.
    """
    t = k * T_c + np.array([0.0, T_d, T_o, T_c, T_c + T_d])
    x = np.array([k * D_s, k * D_s, k * D_s + L, (k + 1) * D_s, (k + 1) * D_s])
    z = np.array([l_fh, l_fh, H, l_fh, l_fh])
    return t, x, z

"""Per-foot vertical load and centre of pressure from DART's contact list (cheap path).

DART reports each contact's point and force (world frame). The vertical forces on the
exoskeleton give, per foot, ``F_z = Σ f_z`` and ``CoP = Σ p f_z / Σ f_z``, and over all
contacts the measured ZMP (on flat ground the CoP of all contacts equals the ZMP).

Assigning a contact to a foot: when only one foot touches the terrain, every contact is
that foot's; when both do and no other body touches, each contact goes to the nearer sole
centre (soles do not overlap); when another body touches too (a fall), a contact counts for
a foot only if it lies within its sole box (± :data:`SOLE_TOL`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["SOLE_TOL", "FootLoads", "foot_loads"]

SOLE_TOL = 0.01
"""Margin around a sole box when testing whether a contact point is on it [m]."""

FootLoads = tuple[float, float, NDArray[np.float64] | None, NDArray[np.float64] | None,
                  NDArray[np.float64] | None]
"""``(F_z_right [N], F_z_left [N], cop_right, cop_left, zmp)``; a CoP is None when unloaded."""


def _in_box(P: NDArray[np.float64], T: NDArray[np.float64], centre: NDArray[np.float64],
            half: NDArray[np.float64]) -> NDArray[np.bool_]:
    local = (P - T[:3, 3]) @ T[:3, :3] - centre
    return (np.abs(local) <= half + SOLE_TOL).all(axis=1)


def foot_loads(contacts: Sequence[object], sign: float, T_right: NDArray[np.float64],
               T_left: NDArray[np.float64], sole_centre: NDArray[np.float64],
               sole_half: NDArray[np.float64], touching: tuple[bool, bool],
               other_body: bool) -> FootLoads:
    """Vertical loads and CoPs of the two feet and the overall ZMP.

    Parameters
    ----------
    contacts : sequence of dartpy.collision.Contact
        The last step's contacts (non-empty).
    sign : float
        +1 if ``contact.force`` acts on the exoskeleton, -1 if on the terrain.
    T_right, T_left : (4, 4) ndarray
        World poses of the foot bodies (origin at the ankle) [m].
    sole_centre, sole_half : (3,) ndarray [m]
        Centre and half-size of the sole box in the foot frame.
    touching : (bool, bool)
        Whether the right / left foot is in collision with the terrain.
    other_body : bool
        Whether a non-foot body is in collision with the terrain.

    Returns
    -------
    FootLoads
    """
    pts = [c.point.tolist() for c in contacts]  # type: ignore[attr-defined]
    fz = [sign * c.force[2] for c in contacts]  # type: ignore[attr-defined]
    ftot = sum(fz)
    zmp = _cop(pts, fz, ftot)
    if not other_body and touching[0] != touching[1]:
        if ftot <= 0.0:
            return 0.0, 0.0, None, None, zmp
        return (ftot, 0.0, zmp, None, zmp) if touching[0] else (0.0, ftot, None, zmp, zmp)
    if other_body:
        P = np.array(pts)
        on_r = _in_box(P, T_right, sole_centre, sole_half)
        on_l = _in_box(P, T_left, sole_centre, sole_half) & ~on_r
        sel_r, sel_l = on_r.tolist(), on_l.tolist()
    else:
        xr, yr = (T_right[:2, :3] @ sole_centre + T_right[:2, 3]).tolist()
        xl, yl = (T_left[:2, :3] @ sole_centre + T_left[:2, 3]).tolist()
        sel_r = [(p[0] - xr) ** 2 + (p[1] - yr) ** 2 <= (p[0] - xl) ** 2 + (p[1] - yl) ** 2
                 for p in pts]
        sel_l = [not r for r in sel_r]
    pr = [p for p, r in zip(pts, sel_r) if r]
    fr = [f for f, r in zip(fz, sel_r) if r]
    pl = [p for p, r in zip(pts, sel_l) if r]
    fl = [f for f, r in zip(fz, sel_l) if r]
    fz_r, fz_l = sum(fr), sum(fl)
    return fz_r, fz_l, _cop(pr, fr, fz_r), _cop(pl, fl, fz_l), zmp


def _cop(pts: list[list[float]], fz: list[float], ftot: float) -> NDArray[np.float64] | None:
    """Σ p f / Σ f over the points (x, y) [m], or None when ``ftot <= 0``."""
    if ftot <= 0.0:
        return None
    return np.array((sum(p[0] * f for p, f in zip(pts, fz)) / ftot,
                     sum(p[1] * f for p, f in zip(pts, fz)) / ftot))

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

__all__ = ["SOLE_TOL", "FootLoads", "foot_loads"]

SOLE_TOL = 0.01
"""Margin around a sole box when testing whether a contact point is on it [m]."""

FootLoads = tuple[float, float, tuple[float, float] | None, tuple[float, float] | None,
                  tuple[float, float] | None]
"""``(F_z_right [N], F_z_left [N], cop_right, cop_left, zmp)``; a CoP is None when unloaded."""


def foot_loads(contacts: Sequence[object], sign: float, T_right: list[list[float]],
               T_left: list[list[float]], sole_centre: tuple[float, float, float],
               sole_half: tuple[float, float, float], touching: tuple[bool, bool],
               other_body: bool) -> FootLoads:
    """Vertical loads and CoPs of the two feet and the overall ZMP.

    Parameters
    ----------
    contacts : sequence of dartpy.collision.Contact
        The last step's contacts (non-empty).
    sign : float
        +1 if ``contact.force`` acts on the exoskeleton, -1 if on the terrain.
    T_right, T_left : (4, 4) nested lists
        World poses of the foot bodies (origin at the ankle) [m].
    sole_centre, sole_half : 3 floats [m]
        Centre and half-size of the sole box in the foot frame.
    touching : (bool, bool)
        Whether the right / left foot is in collision with the terrain.
    other_body : bool
        Whether a non-foot body is in collision with the terrain.

    Returns
    -------
    FootLoads
        CoPs as ``(x, y)`` tuples of floats [m].
    """
    # one pass over DART's contacts: x, y of the point and the vertical force on the body
    data = [(p[0], p[1], sign * f[2]) for p, f in ((c.point.tolist(), c.force.tolist())
                                                    for c in contacts)]  # type: ignore
    zmp = _cop(data)
    if not other_body and touching[0] != touching[1]:
        if zmp is None:
            return 0.0, 0.0, None, None, None
        ftot = sum(d[2] for d in data)
        return (ftot, 0.0, zmp, None, zmp) if touching[0] else (0.0, ftot, None, zmp, zmp)
    if other_body:
        on_r = [_on_sole(x, y, T_right, sole_centre, sole_half) for x, y, _ in data]
        on_l = [not r and _on_sole(x, y, T_left, sole_centre, sole_half)
                for (x, y, _), r in zip(data, on_r)]
    else:
        xr, yr = _sole_xy(T_right, sole_centre)
        xl, yl = _sole_xy(T_left, sole_centre)
        on_r = [(x - xr) ** 2 + (y - yr) ** 2 <= (x - xl) ** 2 + (y - yl) ** 2
                for x, y, _ in data]
        on_l = [not r for r in on_r]
    right = [d for d, r in zip(data, on_r) if r]
    left = [d for d, lft in zip(data, on_l) if lft]
    return (sum(d[2] for d in right), sum(d[2] for d in left), _cop(right), _cop(left), zmp)


def _sole_xy(T: list[list[float]], c: tuple[float, float, float]) -> tuple[float, float]:
    """World x, y of the sole centre ``c`` (foot frame) [m]."""
    return (T[0][0] * c[0] + T[0][1] * c[1] + T[0][2] * c[2] + T[0][3],
            T[1][0] * c[0] + T[1][1] * c[1] + T[1][2] * c[2] + T[1][3])


def _on_sole(x: float, y: float, T: list[list[float]], c: tuple[float, float, float],
             half: tuple[float, float, float]) -> bool:
    """Whether the ground point (x, y) [m] lies within the sole's footprint (± SOLE_TOL).

    The point is expressed in the foot's horizontal axes (x, y columns of its rotation).
    """
    dx, dy = x - T[0][3], y - T[1][3]
    u = dx * T[0][0] + dy * T[1][0] - c[0]
    v = dx * T[0][1] + dy * T[1][1] - c[1]
    return abs(u) <= half[0] + SOLE_TOL and abs(v) <= half[1] + SOLE_TOL


def _cop(data: list[tuple[float, float, float]]) -> tuple[float, float] | None:
    """Σ p f / Σ f over (x, y, f_z) samples [m], or None when Σ f <= 0."""
    ftot = sum(d[2] for d in data)
    if ftot <= 0.0:
        return None
    return (sum(d[0] * d[2] for d in data) / ftot, sum(d[1] * d[2] for d in data) / ftot)

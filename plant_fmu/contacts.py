"""Per-foot vertical load and centre of pressure from DART's contact list (one pass).

DART reports each contact's point and force (world frame). The vertical forces on the
exoskeleton give, per foot, ``F_z = Σ f_z`` and ``CoP = Σ p f_z / Σ f_z``, and over all
contacts the measured ZMP (on flat ground the CoP of all contacts equals the ZMP).

Assigning a contact to a foot: when only one foot touches the terrain, every contact is
that foot's; when both do and no other body touches, each contact goes to the nearer sole
centre (soles do not overlap); when another body touches too (a fall), a contact counts for
a foot only if it lies within its sole box (± :data:`SOLE_TOL`).

The sums are accumulated in one pass over the contacts, in DART's contact order, as plain
Python floats (each contact's point and force are converted once); the three rules differ
only in the function that names a contact's foot. dartpy 6.20 binds no
``BodyNode.getConstraintImpulse``, so a per-foot wrench cannot be read from DART directly.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["SOLE_TOL", "FootLoads", "foot_loads"]

SOLE_TOL = 0.01
"""Margin around a sole box when testing whether a contact point is on it [m]."""

FootLoads = tuple[float, float, tuple[float, float] | None, tuple[float, float] | None,
                  tuple[float, float] | None]
"""``(F_z_right [N], F_z_left [N], cop_right, cop_left, zmp)``; a CoP is None when unloaded."""


_RIGHT, _LEFT, _NEITHER = 0, 1, 2
"""Which foot a contact counts for."""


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
    one_foot = not other_body and touching[0] != touching[1]
    if one_foot:
        owner = _RIGHT if touching[0] else _LEFT

        def foot_of(x: float, y: float) -> int:
            return owner
    elif other_body:
        rr, rl = _sole_frame(T_right, sole_centre), _sole_frame(T_left, sole_centre)
        hx, hy = sole_half[0] + SOLE_TOL, sole_half[1] + SOLE_TOL

        def foot_of(x: float, y: float) -> int:
            return (_RIGHT if _within(x, y, rr, hx, hy) else
                    _LEFT if _within(x, y, rl, hx, hy) else _NEITHER)
    else:
        cr, cl = _sole_xy(T_right, sole_centre), _sole_xy(T_left, sole_centre)

        def foot_of(x: float, y: float) -> int:
            nearer_right = ((x - cr[0]) ** 2 + (y - cr[1]) ** 2
                            <= (x - cl[0]) ** 2 + (y - cl[1]) ** 2)
            return _RIGHT if nearer_right else _LEFT
    fa = xa = ya = 0.0  # all contacts: Σ f_z [N], Σ x f_z, Σ y f_z [N·m]
    fr = xr = yr = fl = xl = yl = 0.0  # the same per foot
    for c in contacts:
        x, y, _ = c.point.tolist()  # type: ignore[attr-defined]
        f = sign * c.force.tolist()[2]  # type: ignore[attr-defined]
        fa += f
        xa += x * f
        ya += y * f
        foot = foot_of(x, y)
        if foot == _RIGHT:
            fr += f
            xr += x * f
            yr += y * f
        elif foot == _LEFT:
            fl += f
            xl += x * f
            yl += y * f
    if one_foot and fa <= 0.0:
        return 0.0, 0.0, None, None, None
    return (fr, fl, (xr / fr, yr / fr) if fr > 0.0 else None,
            (xl / fl, yl / fl) if fl > 0.0 else None,
            (xa / fa, ya / fa) if fa > 0.0 else None)


def _sole_xy(T: list[list[float]], c: tuple[float, float, float]) -> tuple[float, float]:
    """World x, y of the sole centre ``c`` (foot frame) [m]."""
    return (T[0][0] * c[0] + T[0][1] * c[1] + T[0][2] * c[2] + T[0][3],
            T[1][0] * c[0] + T[1][1] * c[1] + T[1][2] * c[2] + T[1][3])


_SoleFrame = tuple[float, float, float, float, float, float, float, float]


def _sole_frame(T: list[list[float]], c: tuple[float, float, float]) -> _SoleFrame:
    """Ankle x, y [m], the foot's x and y axes' world x, y components [1] and the sole
    centre offset ``c[0], c[1]`` [m], for :func:`_within`."""
    return (T[0][3], T[1][3], T[0][0], T[1][0], T[0][1], T[1][1], c[0], c[1])


def _within(x: float, y: float, s: _SoleFrame, hx: float, hy: float) -> bool:
    """Whether the ground point (x, y) [m] lies within the sole's footprint ± the margin:
    the point expressed in the foot's horizontal axes (x, y columns of its rotation)."""
    dx, dy = x - s[0], y - s[1]
    return (abs(dx * s[2] + dy * s[3] - s[6]) <= hx
            and abs(dx * s[4] + dy * s[5] - s[7]) <= hy)

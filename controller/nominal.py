"""Smallest joint-space inertia of the nominal model, for sizing α (TDE stability).

Time-delay estimation with measured acceleration is stable on joint ``i`` when the nominal
inertia :math:`\\bar M_i = 1/\\alpha_i` satisfies :math:`0 < \\bar M_i < 2 M_{ii}(q)` for
every configuration (``shared/REFERENCES.md`` §3), i.e.

.. math::

    \\alpha_i > \\frac{1}{2\\,\\min_q M_{ii}(q)} .

The smallest :math:`M_{ii}` a joint sees is in swing, with the pelvis as the base: the
links distal to the joint (towards its foot) turning about the joint axis, plus the
actuator's reflected inertia (``ExoParams.armature``). In stance the joint carries the
whole body and :math:`M_{ii}` is far larger, so the swing value bounds the minimum.

For joint ``i`` this module sums, over the massive segments distal to it,
:math:`a^T I_c a + m\\,\\lVert (c - p) - ((c - p)\\cdot a)\\,a\\rVert^2` (axis ``a`` through
``p``, segment CoM ``c``, inertia :math:`I_c` about the CoM in world axes), takes the
minimum over a deterministic sample of postures inside the joint limits, and adds the
armature. Axes and positions come from the D-H chain of :mod:`plant_fmu.kinematics`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from plant_fmu.kinematics import R_WORLD_FRAME0, chain_transforms
from plant_fmu.params import N_JOINTS, ExoParams, Segment

__all__ = ["DISTAL_SEGMENTS", "swing_inertia", "min_joint_inertia", "alpha_from_model"]

# Each massive leg segment's body frame from the D-H chain: (frame giving its origin,
# frame giving its rotation). The right-leg D-H frame i turns with theta_i, i.e. with the
# body on the pelvis side of joint i, so a right-leg segment takes its rotation from the
# frame below its origin; left-leg frames turn with the foot-side body.
_FRAMES_OF_SEGMENT: dict[str, tuple[int, int]] = {
    "right_foot": (0, 0), "right_shank": (3, 2), "right_thigh": (4, 3),
    "left_thigh": (7, 7), "left_shank": (8, 8), "left_foot": (10, 10),
}

DISTAL_SEGMENTS: tuple[tuple[str, ...], ...] = (
    ("right_foot",),
    ("right_foot",),
    ("right_foot", "right_shank"),
    ("right_foot", "right_shank", "right_thigh"),
    ("right_foot", "right_shank", "right_thigh"),
    ("left_thigh", "left_shank", "left_foot"),
    ("left_thigh", "left_shank", "left_foot"),
    ("left_shank", "left_foot"),
    ("left_foot",),
    ("left_foot",),
)
"""Massive segments moved by joint ``i`` (index ``i-1``) when its leg swings."""


def _segment_terms(seg: Segment, T_body: NDArray[np.float64], axis: NDArray[np.float64],
                   point: NDArray[np.float64]) -> NDArray[np.float64]:
    """Inertia [kg·m²] of one segment about the axis (``(N,3)`` axis/point, ``(N,4,4)`` T)."""
    R = T_body[:, :3, :3]
    com = T_body[:, :3, 3] + R @ np.asarray(seg.com)
    a_body = np.einsum("nji,nj->ni", R, axis)  # axis in body coordinates
    rot = np.einsum("ni,i,ni->n", a_body, np.asarray(seg.inertia), a_body)
    r = com - point
    r_perp = r - np.sum(r * axis, axis=1, keepdims=True) * axis
    return rot + seg.mass * np.sum(r_perp * r_perp, axis=1)


def _segment_frames(params: ExoParams, q: NDArray[np.float64]
                    ) -> tuple[NDArray[np.float64], dict[str, NDArray[np.float64]]]:
    """D-H transforms (frame-0 coordinates) and each leg segment's world-axis body frame."""
    T = chain_transforms(params, q)  # (N, 11, 4, 4)
    T0 = chain_transforms(params, np.zeros(N_JOINTS))
    bodies = {}
    for name, (f_origin, f_rot) in _FRAMES_OF_SEGMENT.items():
        C = (R_WORLD_FRAME0 @ T0[f_rot, :3, :3]).T  # body axes = world axes at q = 0
        Tb = np.zeros(q.shape[:1] + (4, 4))
        Tb[:, :3, :3] = R_WORLD_FRAME0 @ T[:, f_rot, :3, :3] @ C
        Tb[:, :3, 3] = (R_WORLD_FRAME0 @ T[:, f_origin, :3, 3, None])[..., 0]
        Tb[:, 3, 3] = 1.0
        bodies[name] = Tb
    return T, bodies


def swing_inertia(params: ExoParams, q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Swing-leg inertia about each joint axis, links only (no armature).

    Parameters
    ----------
    params : ExoParams
        Nominal model.
    q : (N, 10) ndarray [rad]
        Postures.

    Returns
    -------
    M : (N, 10) ndarray [kg·m²]
        ``M[:, i-1]``: inertia of the segments distal to joint ``i`` about its axis.
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    T_dh, bodies = _segment_frames(params, q)
    segs = {s.name: s for s in params.segments()}
    out = np.zeros((q.shape[0], N_JOINTS))
    for i in range(N_JOINTS):
        axis = (R_WORLD_FRAME0 @ T_dh[:, i + 1, :3, 2, None])[..., 0]
        point = (R_WORLD_FRAME0 @ T_dh[:, i + 1, :3, 3, None])[..., 0]
        for name in DISTAL_SEGMENTS[i]:
            out[:, i] += _segment_terms(segs[name], bodies[name], axis, point)
    return out


def min_joint_inertia(params: ExoParams, *, n_grid: int = 9) -> NDArray[np.float64]:
    """Smallest joint-space inertia :math:`\\min_q M_{ii}(q)` of each joint [kg·m²].

    :math:`M_{ii}` of a swinging joint depends only on the joints between it and its foot
    (right leg: ``q1..q4``; left leg: ``q7..q10``), so the minimum is taken over a full grid
    of ``n_grid`` equally spaced values (limits included) of those four joints per leg
    (``n_grid**4`` postures, deterministic), and the armature is added.

    Returns
    -------
    M_min : (10,) ndarray [kg·m²]
    """
    if n_grid < 2:
        raise ValueError(f"n_grid must be >= 2, got {n_grid!r}")
    lo, hi = np.asarray(params.q_min), np.asarray(params.q_max)
    q = np.zeros((n_grid ** 4, N_JOINTS))
    axes = np.meshgrid(*([np.linspace(0.0, 1.0, n_grid)] * 4), indexing="ij")
    frac = np.stack([a.ravel() for a in axes], axis=1)  # (n_grid**4, 4)
    for k, (jr, jl) in enumerate(zip((0, 1, 2, 3), (9, 8, 7, 6), strict=True)):
        q[:, jr] = lo[jr] + (hi[jr] - lo[jr]) * frac[:, k]
        q[:, jl] = lo[jl] + (hi[jl] - lo[jl]) * frac[:, k]
    return swing_inertia(params, q).min(axis=0) + np.asarray(params.armature)


def alpha_from_model(params: ExoParams, *, margin: float = 2.0) -> NDArray[np.float64]:
    """α per joint with a stability margin: ``alpha = margin / (2 min M_ii)`` [rad/(s²·N·m)].

    ``margin > 1`` keeps the nominal inertia ``1/alpha = 2 min M_ii / margin`` below the
    stability bound ``2 min M_ii``; the default ``margin = 2`` gives ``M̄ = min M_ii``.

    Raises
    ------
    ValueError
        ``margin <= 1`` (at or beyond the stability boundary).
    """
    if not margin > 1.0:
        raise ValueError(f"alpha margin must be > 1 (TDE stability), got {margin!r}")
    return margin / (2.0 * min_joint_inertia(params))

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
``p``, segment CoM ``c``, inertia :math:`I_c` about the CoM in world axes)
(:func:`swing_inertia`); :func:`swing_mass_matrix` builds the whole swing-leg
:math:`M(q)` from Jacobians, with the armature added the way the plant adds it. Minima are
taken over a deterministic grid of postures inside the joint limits. Axes and positions
come from the D-H chain of :mod:`plant_fmu.kinematics`.

Coupling: decoupled TDE on the coupled legs is stable for
:math:`\\kappa = \\max_q \\lambda_{max}(M(q)^{-1}\\bar M) < 2` (:func:`tde_coupling_number`),
which the per-joint rule alone does not guarantee; :func:`alpha_from_model` sizes α on
the effective inertia :math:`\\min_q 1/(M(q)^{-1})_{ii}` of this pelvis-fixed swing model.
That is not enough on the floating plant (κ = 2.1 on DART's floating base for margin 3,
1.43 fixed): the default exoskeleton tuning (``controller/tuning.toml`` ``[exoskeleton]``)
stores a nominal inertia sized on the coupled condition of the floating-base model, and
uses :func:`min_joint_inertia` and :func:`tde_coupling_number` of this module as checks.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from plant_fmu.kinematics import R_WORLD_FRAME0, chain_transforms
from plant_fmu.params import N_JOINTS, ExoParams, Segment

__all__ = [
    "DISTAL_SEGMENTS",
    "alpha_from_model",
    "min_effective_inertia",
    "min_joint_inertia",
    "swing_inertia",
    "swing_mass_matrix",
    "tde_coupling_number",
]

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


def _posture_grid(params: ExoParams, n_grid: int) -> NDArray[np.float64]:
    """``n_grid**4`` postures: a full grid of the four foot-side joints of each leg [rad]."""
    if n_grid < 2:
        raise ValueError(f"n_grid must be >= 2, got {n_grid!r}")
    lo, hi = np.asarray(params.q_min), np.asarray(params.q_max)
    q = np.zeros((n_grid ** 4, N_JOINTS))
    axes = np.meshgrid(*([np.linspace(0.0, 1.0, n_grid)] * 4), indexing="ij")
    frac = np.stack([a.ravel() for a in axes], axis=1)  # (n_grid**4, 4)
    for k, (jr, jl) in enumerate(zip((0, 1, 2, 3), (9, 8, 7, 6), strict=True)):
        q[:, jr] = lo[jr] + (hi[jr] - lo[jr]) * frac[:, k]
        q[:, jl] = lo[jl] + (hi[jl] - lo[jl]) * frac[:, k]
    return q


def min_joint_inertia(params: ExoParams, *, n_grid: int = 9) -> NDArray[np.float64]:
    """Smallest joint-space inertia :math:`\\min_q M_{ii}(q)` of each joint [kg·m²].

    :math:`M_{ii}` of a swinging joint depends only on the joints between it and its foot
    (right leg: ``q1..q4``; left leg: ``q7..q10``), so the minimum is taken over a full grid
    of ``n_grid`` equally spaced values (limits included) of those four joints per leg
    (``n_grid**4`` postures, deterministic). The armature enters as the plant builds it
    (:func:`swing_mass_matrix`, ``armature="link"``).

    Returns
    -------
    M_min : (10,) ndarray [kg·m²]
    """
    M = swing_mass_matrix(params, _posture_grid(params, n_grid))
    return np.diagonal(M, axis1=1, axis2=2).min(axis=0)


def swing_mass_matrix(params: ExoParams, q: NDArray[np.float64], *,
                      armature: str = "link") -> NDArray[np.float64]:
    """Joint-space inertia of both swinging legs with the pelvis fixed, armature included.

    :math:`M = \\sum_b m_b J_{v,b}^T J_{v,b} + J_{\\omega,b}^T I_b J_{\\omega,b}` over the
    six leg segments, with Jacobian columns ``a × (c - p)`` and ``a`` for the joints
    between the pelvis and the segment. The two legs do not couple (block diagonal).

    Parameters
    ----------
    params : ExoParams
    q : (N, 10) ndarray [rad]
    armature : {"link", "diagonal"}
        How ``ExoParams.armature`` J_i enters: ``"link"`` as the plant builds it
        (:mod:`plant_fmu.model`: rotational inertia ``J_i a_i a_iᵀ`` added to the foot-side
        child body of joint ``i``, which also couples it to the joints between that body and
        the pelvis, ``M_jk += J_i (a_i·a_j)(a_i·a_k)``), or ``"diagonal"`` (an ideal rotor:
        ``M_ii += J_i`` only).

    Returns
    -------
    M : (N, 10, 10) ndarray [kg·m²]
    """
    if armature not in ("link", "diagonal"):
        raise ValueError(f"armature must be 'link' or 'diagonal', got {armature!r}")
    q = np.atleast_2d(np.asarray(q, dtype=float))
    T_dh, bodies = _segment_frames(params, q)
    axes = np.einsum("ij,nkj->nki", R_WORLD_FRAME0, T_dh[:, 1:, :3, 2])  # (N, 10, 3)
    points = np.einsum("ij,nkj->nki", R_WORLD_FRAME0, T_dh[:, 1:, :3, 3])
    segs = {s.name: s for s in params.segments()}
    M = np.zeros((q.shape[0], N_JOINTS, N_JOINTS))
    for name, seg in segs.items():
        if name not in _FRAMES_OF_SEGMENT:
            continue
        joints = [i for i in range(N_JOINTS) if name in DISTAL_SEGMENTS[i]]
        R = bodies[name][:, :3, :3]
        com = bodies[name][:, :3, 3] + R @ np.asarray(seg.com)
        a = axes[:, joints]  # (N, k, 3)
        Jv = np.cross(a, com[:, None, :] - points[:, joints])  # (N, k, 3)
        I_world = R @ np.diag(seg.inertia) @ np.swapaxes(R, 1, 2)
        block = seg.mass * Jv @ np.swapaxes(Jv, 1, 2) + a @ I_world @ np.swapaxes(a, 1, 2)
        M[:, np.ix_(joints, joints)[0], np.ix_(joints, joints)[1]] += block
    J = np.asarray(params.armature)
    if armature == "diagonal":
        M[:, np.arange(N_JOINTS), np.arange(N_JOINTS)] += J
        return M
    for i in range(N_JOINTS):  # joints from the pelvis to joint i (inclusive) see its child
        chain = list(range(i, 5)) if i < 5 else list(range(5, i + 1))
        proj = np.einsum("nj,nkj->nk", axes[:, i], axes[:, chain])  # a_i · a_k
        M[:, np.ix_(chain, chain)[0], np.ix_(chain, chain)[1]] += (
            J[i] * proj[:, :, None] * proj[:, None, :])
    return M


def min_effective_inertia(params: ExoParams, *, n_grid: int = 9) -> NDArray[np.float64]:
    """Smallest effective inertia :math:`\\min_q 1/(M(q)^{-1})_{ii}` of each joint [kg·m²].

    The inertia joint ``i`` feels when the other swing-leg joints are free (articulated
    inertia); it is at most :math:`M_{ii}` and accounts for the coupling between joints.
    Minimised over the grid of :func:`min_joint_inertia` (armature as the plant builds it).
    """
    M = swing_mass_matrix(params, _posture_grid(params, n_grid))
    return (1.0 / np.diagonal(np.linalg.inv(M), axis1=1, axis2=2)).min(axis=0)


def tde_coupling_number(params: ExoParams, alpha: ArrayLike, *,
                        n_grid: int = 9) -> float:
    """:math:`\\kappa = \\max_q \\lambda_{max}(M(q)^{-1}\\bar M)`, :math:`\\bar M = diag(1/\\alpha)`.

    With measured acceleration and ε = one period the acceleration error of decoupled TDE
    on the coupled swing legs evolves as :math:`(I - M^{-1}\\bar M)` per sample, so TDE
    is stable for :math:`\\kappa < 2` (for one joint: :math:`\\bar M < 2 M_{ii}`).

    Returns
    -------
    kappa : float [-]
    """
    M = swing_mass_matrix(params, _posture_grid(params, n_grid))
    s = np.sqrt(1.0 / np.asarray(alpha, dtype=float))
    B = s[:, None] * np.linalg.inv(M) * s[None, :]  # symmetric, same spectrum
    return float(np.linalg.eigvalsh(B)[:, -1].max())


def alpha_from_model(params: ExoParams, *, margin: float = 3.0,
                     n_grid: int = 9) -> NDArray[np.float64]:
    """α per joint with a stability margin, ``alpha = margin / (2 m_eff)`` [rad/(s²·N·m)].

    ``m_eff`` is :func:`min_effective_inertia` (<= ``min M_ii``), so the single-joint
    condition ``alpha > 1/(2 min M_ii)`` holds with the factor ``margin``, and the coupled
    condition :func:`tde_coupling_number` ``< 2`` is met too for the nominal swing model
    (3.0 gives κ = 1.43, measured in the tests and against DART's fixed-base mass matrix
    with the pelvis as the base of both legs). Not the default: on the assembled plant
    this α gives κ = 2.1 floating (> 2) / 1.43 fixed (``tests/walking/test_tuning.py``).

    Raises
    ------
    ValueError
        ``margin <= 1`` (at or beyond the stability boundary).
    """
    if not margin > 1.0:
        raise ValueError(f"alpha margin must be > 1 (TDE stability), got {margin!r}")
    return margin / (2.0 * min_effective_inertia(params, n_grid=n_grid))

"""Denavit-Hartenberg forward kinematics of the paper's Table 1 (Eq. 1), numpy only.

The chain runs from the right ankle (frame 0) up the right leg, across the pelvis and down
the left leg to the left ankle (frame 10). Modified (Craig) D-H convention, Eq. (1):

.. math::

    {}^{i-1}T_i = R_x(\\alpha_{i-1})\\,T_x(a_{i-1})\\,R_z(\\theta_i)\\,T_z(d_i)

Frame 0 is fixed to the right foot with ``x0`` up, ``y0`` to the right and ``z0`` forward
(world axes when the foot is flat: :data:`R_WORLD_FRAME0`), so that joint 1 (ankle roll)
turns about the forward axis. Frame ``i`` moves with the body after joint ``i``:
frame 0 the right foot, 1 the right ankle link (between ankle roll and pitch), 2 the right
shank, 3 the right thigh, 4 the right hip link (between hip pitch and roll), 5 the pelvis,
6 the left hip link, 7 the left thigh, 8 the left shank, 9 the left ankle link, 10 the left
foot (:data:`BODY_OF_FRAME`; checked against DART in tests/plant_fmu).

Frame origins: 0-2 right ankle, 3 right knee, 4-5 right hip, 6-7 left hip, 8 left knee,
9-10 left ankle. With all angles zero both legs are straight and vertical.

All functions are vectorised over leading axes of ``q``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from plant_fmu.params import N_JOINTS, ExoParams

__all__ = [
    "BODY_OF_FRAME",
    "R_WORLD_FRAME0",
    "body_frames_from_right_foot",
    "chain_transforms",
    "dh_matrix",
    "dh_table",
]

R_WORLD_FRAME0: NDArray[np.float64] = np.array(
    [[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]]
)
"""Rotation of D-H frame 0 in world axes when the right foot is flat (columns x0, y0, z0)."""

BODY_OF_FRAME: tuple[str, ...] = (
    "right_foot", "right_ankle_link", "right_shank", "right_thigh", "right_hip_link",
    "pelvis", "left_hip_link", "left_thigh", "left_shank", "left_ankle_link", "left_foot",
)
"""Name of the body that D-H frame ``i`` (index ``i`` = 0..10) is attached to."""

_DEG90 = np.pi / 2.0


def dh_matrix(alpha_prev: ArrayLike, a_prev: ArrayLike, theta: ArrayLike,
              d: ArrayLike) -> NDArray[np.float64]:
    """Homogeneous transform :math:`{}^{i-1}T_i` of Eq. (1).

    Parameters
    ----------
    alpha_prev : array_like [rad]
        Link twist :math:`\\alpha_{i-1}`.
    a_prev : array_like [m]
        Link length :math:`a_{i-1}`.
    theta : array_like [rad]
        Joint angle :math:`\\theta_i` (offset included).
    d : array_like [m]
        Link offset :math:`d_i`.

    Returns
    -------
    T : (..., 4, 4) ndarray
        Broadcast over the inputs' shapes.
    """
    al, a, th, dd = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                          for x in (alpha_prev, a_prev, theta, d)))
    ca, sa, ct, st = np.cos(al), np.sin(al), np.cos(th), np.sin(th)
    T = np.zeros(al.shape + (4, 4))
    T[..., 0, 0] = ct
    T[..., 0, 1] = -st
    T[..., 0, 3] = a
    T[..., 1, 0] = st * ca
    T[..., 1, 1] = ct * ca
    T[..., 1, 2] = -sa
    T[..., 1, 3] = -dd * sa
    T[..., 2, 0] = st * sa
    T[..., 2, 1] = ct * sa
    T[..., 2, 2] = ca
    T[..., 2, 3] = dd * ca
    T[..., 3, 3] = 1.0
    return T


def dh_table(params: ExoParams) -> dict[str, NDArray[np.float64]]:
    """Table 1 as arrays of length 10 (row ``i-1`` for joint ``i``).

    Returns
    -------
    dict with ``alpha`` [rad] (:math:`\\alpha_{i-1}`), ``a`` [m] (:math:`a_{i-1}`),
    ``d`` [m] (:math:`d_i`) and ``offset`` [rad] (added to :math:`\\theta_i`).
    """
    l1, l2, l3 = params.l_1, params.l_2, params.l_3
    return {
        "alpha": np.array([0, _DEG90, 0, 0, -_DEG90, 0, _DEG90, 0, 0, _DEG90], dtype=float),
        "a": np.array([0, 0, l3, l2, 0, l1, 0, l2, l3, 0], dtype=float),
        "d": np.zeros(N_JOINTS),
        "offset": np.array([0, 0, 0, 0, -_DEG90, _DEG90, np.pi, 0, 0, 0], dtype=float),
    }


def chain_transforms(params: ExoParams, q: ArrayLike) -> NDArray[np.float64]:
    """Transforms :math:`{}^0T_i` of every D-H frame, ``i = 0..10``.

    Parameters
    ----------
    params : ExoParams
        Nominal model (lengths ``l_1``, ``l_2``, ``l_3``).
    q : (..., 10) array_like [rad]
        Joint angles θ_1..θ_10.

    Returns
    -------
    T : (..., 11, 4, 4) ndarray
        ``T[..., i]`` maps frame-``i`` coordinates to frame-0 coordinates [m].
    """
    q = np.asarray(q, dtype=float)
    if q.shape[-1] != N_JOINTS:
        raise ValueError(f"q must have {N_JOINTS} joint angles in its last axis, got {q.shape}")
    tab = dh_table(params)
    links = dh_matrix(tab["alpha"], tab["a"], q + tab["offset"], tab["d"])  # (..., 10, 4, 4)
    out = np.empty(q.shape[:-1] + (N_JOINTS + 1, 4, 4))
    out[..., 0, :, :] = np.eye(4)
    for i in range(N_JOINTS):
        out[..., i + 1, :, :] = out[..., i, :, :] @ links[..., i, :, :]
    return out


def _frame_to_body_rotations(params: ExoParams) -> NDArray[np.float64]:
    """Constant rotations from each D-H frame to its body's frame, (11, 3, 3).

    A body frame is aligned with the world at the zero posture (see :mod:`plant_fmu.params`),
    so the constant is ``(R_WORLD_FRAME0 · ⁰R_i(0))ᵀ``.
    """
    T0 = chain_transforms(params, np.zeros(N_JOINTS))
    return np.swapaxes(R_WORLD_FRAME0 @ T0[:, :3, :3], -1, -2)


def body_frames_from_right_foot(params: ExoParams, q: ArrayLike) -> NDArray[np.float64]:
    """World-axis transforms of the D-H frames' bodies with the right foot flat at the origin.

    The right ankle is at the world origin and the right foot's axes are the world axes.
    The transform ``out[..., i]`` has the rotation of body :data:`BODY_OF_FRAME` ``[i]``
    and the origin of D-H frame ``i`` (both in world coordinates).

    Parameters
    ----------
    params : ExoParams
    q : (..., 10) array_like [rad]

    Returns
    -------
    T : (..., 11, 4, 4) ndarray [m]
    """
    T = chain_transforms(params, q)
    C = _frame_to_body_rotations(params)
    out = np.zeros_like(T)
    out[..., :3, :3] = R_WORLD_FRAME0 @ T[..., :3, :3] @ C
    out[..., :3, 3] = (R_WORLD_FRAME0 @ T[..., :3, 3, None])[..., 0]
    out[..., 3, 3] = 1.0
    return out

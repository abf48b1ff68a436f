"""Where the plant stands: the pelvis pose that puts the feet on the ground, and poses as
``[x, y, z, roll, pitch, yaw]`` (pure functions of transforms; no DART state)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["pelvis_placement", "pose_xyz_rpy"]


def pose_xyz_rpy(T: list[list[float]]) -> list[float]:
    """``[x, y, z, roll, pitch, yaw]`` [m, rad] of a 4×4 pose (nested lists),
    ``R = Rz(yaw) Ry(pitch) Rx(roll)``."""
    (r00, _, _, x), (r10, _, _, y), (r20, r21, r22, z), _ = T
    return [x, y, z, math.atan2(r21, r22), math.asin(max(-1.0, min(1.0, -r20))),
            math.atan2(r10, r00)]


def pelvis_placement(Tp: NDArray[np.float64], T_right: NDArray[np.float64],
                     T_left: NDArray[np.float64], sole_c: NDArray[np.float64],
                     sole_h: NDArray[np.float64], x: float, y: float,
                     z_ground: float) -> NDArray[np.float64]:
    """Pelvis world pose (4, 4) that sets the right foot flat, the ankle midpoint at
    ``(x, y)`` and the lowest sole corner at ``z_ground`` [m].

    Parameters
    ----------
    Tp, T_right, T_left : (4, 4) ndarray
        World transforms of the pelvis and the two feet for the current joint angles.
    sole_c, sole_h : (3,) ndarray
        Sole box centre and half extents in the foot frame [m].
    x, y, z_ground : float
        Wanted ankle-midpoint x, y and ground height under it [m].
    """
    Tr = np.linalg.inv(Tp) @ T_right
    Tl = np.linalg.inv(Tp) @ T_left
    T = np.linalg.inv(Tr)  # pelvis pose with the right foot flat at the origin
    c, h = sole_c, sole_h
    corners = np.array([[c[0] + sx * h[0], sy * h[1], -2 * h[2]]
                        for sx in (-1, 1) for sy in (-1, 1)])
    zmin = math.inf
    ankles = []
    for Tf in (Tr, Tl):
        Tw = T @ Tf
        ankles.append(Tw[:3, 3])
        zmin = min(zmin, float((corners @ Tw[:3, :3].T + Tw[:3, 3])[:, 2].min()))
    mid = 0.5 * (ankles[0] + ankles[1])
    T[:3, 3] += np.array([x - mid[0], y - mid[1], z_ground - zmin])
    return T

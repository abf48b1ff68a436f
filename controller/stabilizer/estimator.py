"""CoM estimate from measured joint angles and pelvis attitude with the nominal model.

What a real exoskeleton measures: joint encoders (``q``), an IMU on the pelvis (roll,
pitch, yaw) and the foot load cells. The nominal model (:class:`plant_fmu.params.ExoParams`,
D-H chain of :mod:`plant_fmu.kinematics`) gives every segment's CoM relative to the right
ankle for the measured ``q``; the pelvis attitude rotates that shape into the world, and
the loaded feet anchor it: each foot is assumed to rest where the reference put it (no
slip), and with both feet loaded the two anchorings are averaged by vertical force.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller.stabilizer._kernels import estimate_com
from plant_fmu.kinematics import (
    R_WORLD_FRAME0,
    chain_transforms,
    dh_table,
)
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = ["ComEstimator", "rpy_matrix"]

# (D-H frame whose transform locates the segment, offset of the body origin from that
# frame's origin in body axes as a function of params) for the seven massive segments.


def rpy_matrix(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    """Rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` (the plant's ``pelvis_rpy`` convention)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class ComEstimator:
    """Whole-body CoM from ``q`` and the pelvis attitude (nominal model).

    Parameters
    ----------
    params : ExoParams
        Nominal model.
    """

    def __init__(self, params: ExoParams) -> None:
        self.params = params
        p = params
        segs = {s.name: s for s in p.segments()}
        # frame index, body-origin offset from the frame origin (body axes), segment
        self._parts = (
            (5, np.array([0.0, 0.5 * p.l_1, 0.0]), segs["pelvis"]),
            (3, np.array([0.0, 0.0, p.l_2]), segs["right_thigh"]),
            (2, np.array([0.0, 0.0, p.l_3]), segs["right_shank"]),
            (0, np.zeros(3), segs["right_foot"]),
            (7, np.zeros(3), segs["left_thigh"]),
            (8, np.zeros(3), segs["left_shank"]),
            (10, np.zeros(3), segs["left_foot"]),
        )
        self._frames = np.array([f for f, _, _ in self._parts])
        self._local = np.array([off + np.asarray(s.com) for _, off, s in self._parts])
        self._m = np.array([s.mass for _, _, s in self._parts])
        self._m_total = float(self._m.sum())
        tab = dh_table(params)
        self._dh = [(float(tab["alpha"][i]), float(tab["a"][i]), float(tab["offset"][i]))
                    for i in range(N_JOINTS)]
        T0 = chain_transforms(params, np.zeros(N_JOINTS))
        C = np.swapaxes(R_WORLD_FRAME0 @ T0[:, :3, :3], -1, -2)  # D-H frame -> body axes
        self._C = C
        self._need = frozenset(int(i) for i in self._frames) | {5, 10}
        self.R_left_model = np.eye(3)
        self.R_feet = (np.eye(3), np.eye(3))
        """World rotations of the right and left foot from the last :meth:`estimate`."""
        self.feet_vector = np.zeros(3)
        """Left ankle minus right ankle in world axes [m] from the last :meth:`estimate`."""
        self._half = np.array([0.0, 0.5 * p.l_1, 0.0])
        self.pelvis_model = np.zeros(3)
        """Pelvis origin (hip midpoint) with the right foot flat at the origin [m] (last
        :meth:`shape`)."""
        self.a_left_model = np.zeros(3)
        """Left ankle with the right foot flat at the origin [m] (last :meth:`shape`)."""
        self.R_model = np.eye(3)
        """Pelvis rotation with the right foot flat (last :meth:`shape`)."""
        # constants and buffers of the compiled estimate (controller.stabilizer._kernels)
        self._k_dh = np.array(self._dh)
        self._k_C = np.ascontiguousarray(C)
        self._k_frames = self._frames.astype(np.int64)
        self._k_work = np.zeros((15, 4, 4))
        self._k_R_feet = np.zeros((2, 3, 3))
        self._k_R_views = (self._k_R_feet[0], self._k_R_feet[1])

    def frames(self, q: NDArray[np.float64]) -> dict[int, NDArray[np.float64]]:
        """Body transforms of :func:`plant_fmu.kinematics.body_frames_from_right_foot` for
        one posture, only for the D-H frames this estimator needs (dict frame → (4, 4)).

        The same D-H chain (Eq. 1) evaluated with scalar math for a single ``q`` (the
        vectorised version costs ~70 µs per call in the 1 ms loop); equal to it to rounding.
        """
        out: dict[int, NDArray[np.float64]] = {}
        need = self._need
        T = np.eye(4)
        if 0 in need:
            out[0] = self._body(T, 0)
        for i, (al, a, off) in enumerate(self._dh):
            th = float(q[i]) + off
            ca, sa, ct, st = math.cos(al), math.sin(al), math.cos(th), math.sin(th)
            T = T @ np.array(((ct, -st, 0.0, a), (st * ca, ct * ca, -sa, 0.0),
                              (st * sa, ct * sa, ca, 0.0), (0.0, 0.0, 0.0, 1.0)))
            if i + 1 in need:
                out[i + 1] = self._body(T, i + 1)
        return out

    def _body(self, T: NDArray[np.float64], i: int) -> NDArray[np.float64]:
        B = np.eye(4)
        B[:3, :3] = R_WORLD_FRAME0 @ T[:3, :3] @ self._C[i]
        B[:3, 3] = R_WORLD_FRAME0 @ T[:3, 3]
        return B

    def shape(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """Model CoM, left ankle and pelvis rotation with the right foot flat at the origin.

        Also keeps the left foot's rotation in :attr:`R_left_model` (for the foot tilt).

        Returns
        -------
        com : (3,) ndarray [m], ankle_left : (3,) ndarray [m], R_pelvis : (3, 3) ndarray
        """
        F = self.frames(q)
        self.R_left_model = F[10][:3, :3].copy()
        self.pelvis_model = F[5][:3, 3] + F[5][:3, :3] @ self._half
        Tf = np.array([F[int(i)] for i in self._frames])
        pts = Tf[:, :3, 3] + np.einsum("nij,nj->ni", Tf[:, :3, :3], self._local)
        com = (self._m[:, None] * pts).sum(axis=0) / self._m_total
        return com, F[10][:3, 3].copy(), F[5][:3, :3].copy()

    def estimate(self, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                 ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                 weights: tuple[float, float]) -> NDArray[np.float64]:
        """World CoM estimate [m]: :meth:`estimate_numpy` compiled (same numbers, ~1 µs).

        :attr:`R_feet` and :attr:`feet_vector` are overwritten in place by the next call.
        """
        c = estimate_com(q, pelvis_rpy, ankles[0], ankles[1], float(weights[0]),
                         float(weights[1]), self._k_dh, self._k_C, R_WORLD_FRAME0,
                         self._k_frames, self._local, self._m, self._m_total, self._k_work,
                         self._k_R_feet, self.feet_vector)
        self.R_feet = self._k_R_views
        return c

    def estimate_numpy(self, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                       ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                       weights: tuple[float, float]) -> NDArray[np.float64]:
        """World CoM estimate [m] (the numpy reference of :meth:`estimate`).

        Parameters
        ----------
        q : (10,) ndarray [rad]
            Measured joint angles.
        pelvis_rpy : (3,) ndarray [rad]
            Measured pelvis roll, pitch, yaw.
        ankles : pair of (3,) ndarray [m]
            World positions where the right and left foot rest (from the reference).
        weights : pair of float
            Anchoring weights of the right and left foot (vertical forces [N]); both 0
            falls back to equal weights.
        """
        com, a_left, R_model = self.shape(q)
        self.a_left_model, self.R_model = a_left, R_model
        R = rpy_matrix(*pelvis_rpy) @ R_model.T  # model (right foot flat) -> world
        self.R_feet = (R, R @ self.R_left_model)  # world rotations of the right, left foot
        self.feet_vector = R @ a_left  # left ankle minus right ankle, world axes [m]
        w_r, w_l = max(weights[0], 0.0), max(weights[1], 0.0)
        if w_r + w_l <= 0.0:
            w_r = w_l = 1.0
        est_r = ankles[0] + R @ com
        est_l = ankles[1] + R @ (com - a_left)
        return (w_r * est_r + w_l * est_l) / (w_r + w_l)

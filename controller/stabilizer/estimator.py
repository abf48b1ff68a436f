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


def rpy_matrix(roll: float, pitch: float, yaw: float) -> NDArray[np.float64]:
    """Rotation ``Rz(yaw) Ry(pitch) Rx(roll)`` (the plant's ``pelvis_rpy`` convention) [rad]."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class ComEstimator:
    """Whole-body CoM from ``q`` and the pelvis attitude (nominal model).

    Holds the nominal model's constants of the estimate (D-H table, frame → body axes,
    the seven massive segments) and runs the compiled estimate
    (:func:`controller.stabilizer._kernels.estimate_com`).

    Parameters
    ----------
    params : ExoParams
        Nominal model.
    """

    def __init__(self, params: ExoParams) -> None:
        self.params = p = params
        segs = {s.name: s for s in p.segments()}
        # D-H frame whose transform locates the segment, offset of the body origin from
        # that frame's origin (body axes), segment
        parts = (
            (5, np.array([0.0, 0.5 * p.l_1, 0.0]), segs["pelvis"]),
            (3, np.array([0.0, 0.0, p.l_2]), segs["right_thigh"]),
            (2, np.array([0.0, 0.0, p.l_3]), segs["right_shank"]),
            (0, np.zeros(3), segs["right_foot"]),
            (7, np.zeros(3), segs["left_thigh"]),
            (8, np.zeros(3), segs["left_shank"]),
            (10, np.zeros(3), segs["left_foot"]),
        )
        self.frames_used = np.array([f for f, _, _ in parts], dtype=np.int64)
        """D-H frame of each massive segment (7,)."""
        self.local = np.array([off + np.asarray(s.com) for _, off, s in parts])
        """Segment CoMs in their frames' body axes (7, 3) [m]."""
        self.masses = np.array([s.mass for _, _, s in parts])
        """Segment masses (7,) [kg]."""
        self.m_total = float(self.masses.sum())
        """Total mass [kg]."""
        tab = dh_table(params)
        self.dh = np.stack([tab["alpha"], tab["a"], tab["offset"]], axis=1)[:N_JOINTS]
        """D-H α [rad], a [m], θ offset [rad] of Table 1 (10, 3)."""
        T0 = chain_transforms(params, np.zeros(N_JOINTS))
        self.C = np.ascontiguousarray(np.swapaxes(R_WORLD_FRAME0 @ T0[:, :3, :3], -1, -2))
        """D-H frame → body axes rotations (11, 3, 3)."""
        self.R_feet = np.stack([np.eye(3), np.eye(3)])
        """World rotations of the right and left foot from the last :meth:`estimate`."""
        self.feet_vector = np.zeros(3)
        """Left ankle minus right ankle in world axes [m] from the last :meth:`estimate`."""
        self._work = np.zeros((15, 4, 4))

    def estimate(self, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                 ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                 weights: tuple[float, float]) -> NDArray[np.float64]:
        """World CoM estimate (3,) [m].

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

        :attr:`R_feet` and :attr:`feet_vector` are overwritten in place.
        """
        f64 = np.float64
        return estimate_com(np.asarray(q, f64), np.asarray(pelvis_rpy, f64),
                            np.asarray(ankles[0], f64), np.asarray(ankles[1], f64),
                            float(weights[0]), float(weights[1]), self.dh, self.C,
                            R_WORLD_FRAME0, self.frames_used, self.local, self.masses,
                            self.m_total, self._work, self.R_feet, self.feet_vector)

"""Layout of the plant's outputs: one flat real vector and three flags (the FMU contract).

The plant fills one preallocated real vector per step (:data:`REAL_OUTPUTS` order) and three
Booleans (:data:`BOOL_OUTPUTS`); :class:`PlantOutputs` is a read-only named view of both.
The FMU adapter moves the whole vector in one call, so the layout here is the FMU's too:
output ``name`` of size ``n`` becomes FMI variables ``name[1]`` … ``name[n]`` (``name`` alone
when ``n == 1``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BOOL_OUTPUTS",
    "N_REAL_OUTPUTS",
    "REAL_OUTPUTS",
    "REAL_SLICES",
    "PlantOutputs",
    "real_output_names",
]

REAL_OUTPUTS: tuple[tuple[str, int, str, str], ...] = (
    ("q", 10, "rad", ("measured joint angle theta_i (Table 1 numbering, D-H sign "
                     "convention; the encoder's reading, exact on the ideal plant)")),
    ("dq", 10, "rad/s", "measured joint velocity"),
    ("ddq", 10, "rad/s2", ("measured joint acceleration (exact: over the last DART step, "
                          "(v1 - v0)/dt)")),
    ("pelvis_pos", 3, "m", "pelvis origin (hip midpoint) in the world"),
    ("pelvis_rpy", 3, "rad", ("measured pelvis roll, pitch, yaw (R = Rz(yaw) Ry(pitch) "
                             "Rx(roll))")),
    ("pelvis_vel", 3, "m/s", "linear velocity of the pelvis origin, world frame"),
    ("com", 3, "m", "whole-body centre of mass in the world"),
    ("F_z_right", 1, "N", "measured vertical ground reaction force on the right foot"),
    ("F_z_left", 1, "N", "measured vertical ground reaction force on the left foot"),
    ("cop_right", 2, "m", ("measured right foot centre of pressure x, y (ankle x, y when "
                          "unloaded)")),
    ("cop_left", 2, "m", ("measured left foot centre of pressure x, y (ankle x, y when "
                         "unloaded)")),
    ("zmp", 2, "m", ("overall measured CoP/ZMP x, y of all ground contacts "
                    "(CoM projection when airborne)")),
    ("ankle_right", 3, "m", "right ankle joint centre in the world"),
    ("ankle_left", 3, "m", "left ankle joint centre in the world"),
    ("foot_rpy_right", 3, "rad", "right foot roll, pitch, yaw"),
    ("foot_rpy_left", 3, "rad", "left foot roll, pitch, yaw"),
    # the exact values behind the measured ones above (equal on the ideal plant)
    ("q_true", 10, "rad", "exact joint angle (q is the encoder's reading)"),
    ("dq_true", 10, "rad/s", "exact joint velocity (dq is the encoder's difference)"),
    ("ddq_true", 10, "rad/s2", "exact joint acceleration over the last DART step"),
    ("pelvis_rpy_true", 3, "rad", "exact pelvis roll, pitch, yaw (pelvis_rpy is the IMU's)"),
    ("pelvis_omega", 3, "rad/s", ("pelvis angular velocity, world frame, as the IMU measures "
                                 "it")),
    ("pelvis_omega_true", 3, "rad/s", "exact pelvis angular velocity, world frame"),
    ("F_z_right_true", 1, "N", "exact vertical ground reaction force on the right foot"),
    ("F_z_left_true", 1, "N", "exact vertical ground reaction force on the left foot"),
    ("cop_right_true", 2, "m", "exact right foot centre of pressure x, y"),
    ("cop_left_true", 2, "m", "exact left foot centre of pressure x, y"),
    ("zmp_true", 2, "m", "exact overall CoP/ZMP x, y of all ground contacts"),
    ("tau_applied", 10, "N.m", ("actuator torque on the joint after delay, lag, torque-speed "
                               "line and saturation (before joint friction)")),
)
"""Real outputs in vector order: (name, size, unit, description); units in FMI spelling."""

BOOL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("contact_right", "right foot carries more than CONTACT_FORCE_MIN vertically"),
    ("contact_left", "left foot carries more than CONTACT_FORCE_MIN vertically"),
    ("fallen", ("pelvis below FALL_HEIGHT above the terrain or a non-foot body touched the "
               "terrain (latched until reset)")),
)
"""Boolean outputs in order: (name, description)."""


def _slices() -> dict[str, slice]:
    out, i = {}, 0
    for name, n, _, _ in REAL_OUTPUTS:
        out[name] = slice(i, i + n)
        i += n
    return out


REAL_SLICES: dict[str, slice] = _slices()
"""Slice of each real output in the flat vector."""

N_REAL_OUTPUTS: int = sum(n for _, n, _, _ in REAL_OUTPUTS)
"""Length of the flat real output vector (119)."""


def real_output_names() -> list[str]:
    """FMI names of the real outputs in vector order (``q[1]`` … ``foot_rpy_left[3]``)."""
    names = []
    for name, n, _, _ in REAL_OUTPUTS:
        names += [name] if n == 1 else [f"{name}[{k}]" for k in range(1, n + 1)]
    return names


@dataclass(frozen=True)
class PlantOutputs:
    """Named read-only view of one output sample (arrays are copies, SI units).

    Attributes
    ----------
    q, dq, ddq : (10,) ndarray [rad], [rad/s], [rad/s²]
    pelvis_pos, pelvis_rpy, pelvis_vel, com : (3,) ndarray [m], [rad], [m/s], [m]
    F_z_right, F_z_left : float [N]
    cop_right, cop_left, zmp : (2,) ndarray [m]
    ankle_right, ankle_left, foot_rpy_right, foot_rpy_left : (3,) ndarray [m], [rad]
    q_true, dq_true, ddq_true, tau_applied : (10,) ndarray [rad], [rad/s], [rad/s²], [N·m]
    pelvis_rpy_true, pelvis_omega, pelvis_omega_true : (3,) ndarray [rad], [rad/s]
    F_z_right_true, F_z_left_true : float [N]
    cop_right_true, cop_left_true, zmp_true : (2,) ndarray [m]
    contact_right, contact_left, fallen : bool
    """

    q: NDArray[np.float64]
    dq: NDArray[np.float64]
    ddq: NDArray[np.float64]
    pelvis_pos: NDArray[np.float64]
    pelvis_rpy: NDArray[np.float64]
    pelvis_vel: NDArray[np.float64]
    com: NDArray[np.float64]
    F_z_right: float
    F_z_left: float
    cop_right: NDArray[np.float64]
    cop_left: NDArray[np.float64]
    zmp: NDArray[np.float64]
    ankle_right: NDArray[np.float64]
    ankle_left: NDArray[np.float64]
    foot_rpy_right: NDArray[np.float64]
    foot_rpy_left: NDArray[np.float64]
    q_true: NDArray[np.float64]
    dq_true: NDArray[np.float64]
    ddq_true: NDArray[np.float64]
    pelvis_rpy_true: NDArray[np.float64]
    pelvis_omega: NDArray[np.float64]
    pelvis_omega_true: NDArray[np.float64]
    F_z_right_true: float
    F_z_left_true: float
    cop_right_true: NDArray[np.float64]
    cop_left_true: NDArray[np.float64]
    zmp_true: NDArray[np.float64]
    tau_applied: NDArray[np.float64]
    contact_right: bool
    contact_left: bool
    fallen: bool

    @classmethod
    def from_vectors(cls, y: NDArray[np.float64], flags: NDArray[np.bool_]) -> PlantOutputs:
        """Build the view from the flat real vector ``y`` and the three flags."""
        kw: dict[str, object] = {}
        for name, n, _, _ in REAL_OUTPUTS:
            v = y[REAL_SLICES[name]]
            kw[name] = float(v[0]) if n == 1 else v.copy()
        for k, (name, _) in enumerate(BOOL_OUTPUTS):
            kw[name] = bool(flags[k])
        return cls(**kw)  # type: ignore[arg-type]

"""A planar 2-link arm in a vertical plane (coupled, gravity), for the controller tests.

Standard rigid-body model :math:`M(q)\\ddot q + C(q,\\dot q)\\dot q + g(q) = \\tau` with
links of mass ``m``, length ``l``, CoM at ``l/2`` and inertia ``m l²/12`` about the CoM.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["L1", "L2", "M1", "M2", "mass_matrix", "min_diagonal_inertia", "rhs"]

M1, M2 = 2.0, 1.5  # [kg]
L1, L2 = 0.5, 0.4  # [m]
_LC1, _LC2 = L1 / 2, L2 / 2
_I1, _I2 = M1 * L1**2 / 12, M2 * L2**2 / 12
_G = 9.81


def mass_matrix(q: NDArray[np.float64]) -> NDArray[np.float64]:
    """Joint-space inertia M(q) [kg·m²]."""
    c2 = np.cos(q[1])
    m11 = _I1 + _I2 + M1 * _LC1**2 + M2 * (L1**2 + _LC2**2 + 2 * L1 * _LC2 * c2)
    m12 = _I2 + M2 * (_LC2**2 + L1 * _LC2 * c2)
    m22 = _I2 + M2 * _LC2**2
    return np.array([[m11, m12], [m12, m22]])


def min_diagonal_inertia() -> NDArray[np.float64]:
    """min_q M_ii(q) (M_11 is smallest at cos q2 = -1) [kg·m²]."""
    return np.diag(mass_matrix(np.array([0.0, np.pi])))


def rhs(t: float, x: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.float64]:
    """State derivative of x = [q1, q2, dq1, dq2] under torque u [N·m]."""
    q, dq = x[:2], x[2:]
    h = -M2 * L1 * _LC2 * np.sin(q[1])
    coriolis = np.array([h * (2 * dq[0] * dq[1] + dq[1] ** 2), -h * dq[0] ** 2])
    gravity = np.array([
        (M1 * _LC1 + M2 * L1) * _G * np.cos(q[0]) + M2 * _LC2 * _G * np.cos(q[0] + q[1]),
        M2 * _LC2 * _G * np.cos(q[0] + q[1]),
    ])
    ddq = np.linalg.solve(mass_matrix(q), u + coriolis * -1.0 - gravity)
    return np.concatenate([dq, ddq])

"""Small dense linear algebra of the stabiliser kernels, rounded as numpy rounds it (private).

The products numpy hands to OpenBLAS are written as its *Haswell* kernels sum them (fused
multiply-adds in a fixed order, :mod:`controller._jit`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller._jit import fma, njit

__all__ = ["clip", "gemm", "gemv3", "rotation_rpy"]


@njit
def gemm(A: NDArray[np.float64], B: NDArray[np.float64], out: NDArray[np.float64],
          transpose_b: bool) -> None:
    """``out = A @ B`` (or ``A @ B.T``) as OpenBLAS's dgemm rounds it (square, n ≤ 4)."""
    n = A.shape[0]
    for i in range(n):
        for j in range(n):
            s = 0.0
            for k in range(n):
                s = fma(A[i, k], B[j, k] if transpose_b else B[k, j], s)
            out[i, j] = s


@njit
def gemv3(A: NDArray[np.float64], x0: float, x1: float, x2: float,
           out: NDArray[np.float64]) -> None:
    """``out = A @ x`` for a 3 × 3 ``A``, as OpenBLAS's dgemv rounds it."""
    for i in range(3):
        out[i] = 0.0 + fma(A[i, 2], x2, fma(A[i, 0], x0, A[i, 1] * x1))


@njit
def rotation_rpy(roll: float, pitch: float, yaw: float, R: NDArray[np.float64]) -> None:
    """``R`` (3, 3) = ``Rz(yaw) Ry(pitch) Rx(roll)``, as
    :func:`controller.stabilizer.estimator.rpy_matrix` rounds it."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    R[0, 0], R[0, 1], R[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    R[1, 0], R[1, 1], R[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    R[2, 0], R[2, 1], R[2, 2] = -sp, cp * sr, cp * cr


@njit
def clip(x: float, lo: float, hi: float) -> float:
    """``np.clip`` of one float (NaN-propagating max, then min)."""
    x = x if (math.isnan(x) or x > lo) else lo
    return x if (math.isnan(x) or x < hi) else hi

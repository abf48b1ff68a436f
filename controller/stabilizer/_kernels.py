"""Compiled kernels of the stabiliser: nominal FK + CoM estimate, one-sample leg IK (private).

Each kernel is the scalar form of a numpy reference kept in the code, written operation by
operation so that it gives the same bits (:mod:`controller._jit`):

- :func:`estimate_com` ↔ :meth:`controller.stabilizer.estimator.ComEstimator.estimate_numpy`
  (D-H chain of Eq. 1 from the right ankle, seven segment CoMs, anchoring at the feet);
- :func:`reanchor_ik` ↔ :func:`controller.gait.kinematics.leg_ik` (Eq. 2-3) for one sample,
  plus the bounded difference to the unshifted reference IK of
  :meth:`controller.stabilizer.stabilizer.Stabilizer._reanchor`.

Units: SI (m, rad); shapes in each docstring.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller._jit import fma, njit

__all__ = ["estimate_com", "reanchor_ik"]


@njit
def _gemm(A: NDArray[np.float64], B: NDArray[np.float64], out: NDArray[np.float64],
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
def _gemv3(A: NDArray[np.float64], x0: float, x1: float, x2: float,
           out: NDArray[np.float64]) -> None:
    """``out = A @ x`` for a 3 × 3 ``A``, as OpenBLAS's dgemv rounds it."""
    for i in range(3):
        out[i] = 0.0 + fma(A[i, 2], x2, fma(A[i, 0], x0, A[i, 1] * x1))


@njit
def estimate_com(q: NDArray[np.float64], rpy: NDArray[np.float64],
                 ankle_r: NDArray[np.float64], ankle_l: NDArray[np.float64],
                 w_r: float, w_l: float, dh: NDArray[np.float64], C: NDArray[np.float64],
                 R0: NDArray[np.float64], frames: NDArray[np.int64],
                 local: NDArray[np.float64], m: NDArray[np.float64], m_total: float,
                 work: NDArray[np.float64], R_feet: NDArray[np.float64],
                 feet_vector: NDArray[np.float64]) -> NDArray[np.float64]:
    """World CoM estimate (3,) [m] from ``q`` (10,) [rad], pelvis ``rpy`` (3,) [rad], the
    resting ankles (3,) [m] and the anchoring weights [N].

    ``dh`` (10, 3): α, a, offset of Table 1; ``C`` (11, 3, 3) D-H frame → body axes; ``R0``
    (3, 3) frame 0 → world; ``frames`` (7,), ``local`` (7, 3) [m], ``m`` (7,) [kg]: the
    segments. Writes ``R_feet`` (2, 3, 3) (world rotations of the right and left foot) and
    ``feet_vector`` (3,) [m]; ``work`` (15, 4, 4) is scratch.
    """
    T, A, P, S = work[11], work[12], work[13], work[14]
    T[:, :] = 0.0
    for i in range(4):
        T[i, i] = 1.0
    for f in range(11):
        if f > 0:  # T = T · (i-1)T_i, Eq. (1)
            i = f - 1
            al, a = dh[i, 0], dh[i, 1]
            th = q[i] + dh[i, 2]
            ca, sa, ct, st = math.cos(al), math.sin(al), math.cos(th), math.sin(th)
            A[0, 0], A[0, 1], A[0, 2], A[0, 3] = ct, -st, 0.0, a
            A[1, 0], A[1, 1], A[1, 2], A[1, 3] = st * ca, ct * ca, -sa, 0.0
            A[2, 0], A[2, 1], A[2, 2], A[2, 3] = st * sa, ct * sa, ca, 0.0
            A[3, 0], A[3, 1], A[3, 2], A[3, 3] = 0.0, 0.0, 0.0, 1.0
            _gemm(T, A, P, False)
            T[:, :] = P
        # body transform of frame f: rotation R0 · R_f · C_f, origin R0 · p_f
        B = work[f]
        _gemm(R0, T[:3, :3], S[:3, :3], False)
        _gemm(S[:3, :3], C[f], B[:3, :3], False)
        _gemv3(R0, T[0, 3], T[1, 3], T[2, 3], S[3, :3])
        B[:3, 3] = S[3, :3]
        B[3, :3] = 0.0
        B[3, 3] = 1.0
    # segment CoMs (np.einsum's two-lane sum) and their mass-weighted sum
    com = np.empty(3)
    for n in range(frames.shape[0]):
        Tn = work[frames[n]]
        for i in range(3):
            p0 = Tn[i, 0] * local[n, 0]
            p1 = Tn[i, 1] * local[n, 1]
            p2 = Tn[i, 2] * local[n, 2]
            e = 0.0 + (((0.0 + p0) + p2) + ((0.0 + p1) + 0.0))
            v = m[n] * (Tn[i, 3] + e)
            com[i] = v if n == 0 else com[i] + v
    for i in range(3):
        com[i] = com[i] / m_total
    a_left = work[10][:3, 3].copy()
    R_model = work[5][:3, :3]
    # pelvis attitude: model (right foot flat) -> world
    roll, pitch, yaw = rpy[0], rpy[1], rpy[2]
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    Rp = S[:3, :3]
    Rp[0, 0], Rp[0, 1], Rp[0, 2] = cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr
    Rp[1, 0], Rp[1, 1], Rp[1, 2] = sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr
    Rp[2, 0], Rp[2, 1], Rp[2, 2] = -sp, cp * sr, cp * cr
    Rw = R_feet[0]
    _gemm(Rp, R_model, Rw, True)
    _gemm(Rw, work[10][:3, :3], R_feet[1], False)
    _gemv3(Rw, a_left[0], a_left[1], a_left[2], feet_vector)
    wr = 0.0 if 0.0 > w_r else w_r
    wl = 0.0 if 0.0 > w_l else w_l
    if wr + wl <= 0.0:
        wr = wl = 1.0
    est_r = np.empty(3)
    est_l = np.empty(3)
    _gemv3(Rw, com[0], com[1], com[2], est_r)
    _gemv3(Rw, com[0] - a_left[0], com[1] - a_left[1], com[2] - a_left[2], est_l)
    out = np.empty(3)
    for i in range(3):
        out[i] = (wr * (ankle_r[i] + est_r[i]) + wl * (ankle_l[i] + est_l[i])) / (wr + wl)
    return out


@njit
def _two_link(fwd: float, rho: float, l_a: float, l_b: float) -> float:
    """Cosine of the knee's deviation angle (as ``controller.gait.kinematics._two_link``);
    NaN when out of reach."""
    r2 = fwd * fwd + rho * rho
    c = (r2 - l_a * l_a - l_b * l_b) / (2.0 * l_a * l_b)
    if not (c <= 1.0 - 1e-12) or not (c >= -1.0):
        return math.nan
    return c


@njit
def reanchor_ik(hip: NDArray[np.float64], hip_shift: NDArray[np.float64],
                half: NDArray[np.float64], ankle_r: NDArray[np.float64],
                ankle_l: NDArray[np.float64], shift: NDArray[np.float64], l2: float,
                l3: float, q_ik: NDArray[np.float64], max_delta: float,
                delta: NDArray[np.float64]) -> int:
    """Leg IK (Eq. 2-3, level pelvis, flat feet) of the shifted hip and footprints, minus
    the unshifted IK ``q_ik`` (10,) [rad], clipped to ± ``max_delta`` [rad] into ``delta``.

    ``hip`` (3,) [m] hip midpoint, ``hip_shift`` (2,) [m], ``half`` (3,) [m] hip midpoint →
    left hip, ``ankle_r``, ``ankle_l`` (3,) [m] planned ankles, ``shift`` (2, 2) [m] their
    x, y shifts. Returns 0, or 1 / 2 when the right / left ankle is out of reach (``delta``
    then unchanged).
    """
    hx, hy, hz = hip[0] + hip_shift[0], hip[1] + hip_shift[1], hip[2] + 0.0
    # d = hip_right - ankle_right, e = ankle_left - hip_left
    d0 = (hx - half[0]) - (ankle_r[0] + shift[0, 0])
    d1 = (hy - half[1]) - (ankle_r[1] + shift[0, 1])
    d2 = (hz - half[2]) - (ankle_r[2] + 0.0)
    e0 = (ankle_l[0] + shift[1, 0]) - (hx + half[0])
    e1 = (ankle_l[1] + shift[1, 1]) - (hy + half[1])
    e2 = (ankle_l[2] + 0.0) - (hz + half[2])
    q1 = math.atan2(-d1, d2)
    rho = math.hypot(d1, d2)
    c3 = _two_link(d0, rho, l3, l2)
    if math.isnan(c3):
        return 1
    q3 = -math.acos(c3)
    q2 = math.atan2(d0, rho) - math.atan2(l2 * math.sin(q3), l3 + l2 * math.cos(q3))
    q6 = math.atan2(e1, -e2)
    rho_l = math.hypot(e1, e2)
    c8 = _two_link(e0, rho_l, l2, l3)
    if math.isnan(c8):
        return 2
    q8 = math.acos(c8)
    q7 = -math.atan2(e0, rho_l) - math.atan2(l3 * math.sin(q8), l2 + l3 * math.cos(q8))
    qs = (q1, q2 - 0.0, q3, -q2 - q3, -q1, q6, q7, q8, -q7 - q8 + 0.0, -q6)
    for j in range(10):
        x = qs[j] - q_ik[j]
        # np.clip: NaN-propagating max, then min
        x = x if (math.isnan(x) or x > -max_delta) else -max_delta
        x = x if (math.isnan(x) or x < max_delta) else max_delta
        delta[j] = x
    return 0

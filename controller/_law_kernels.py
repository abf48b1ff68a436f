"""Compiled steps of the three control laws (private): PID, TDE-iPID, TDE-iPIDESMC.

Each kernel is one sample of the numpy law it replaces (``_law`` of
:class:`~controller.PIDController`, :class:`~controller.TDEiPIDController`,
:class:`~controller.TDEiPIDESMCController`, with :meth:`LawBase._update_integral`,
:meth:`LawBase._saturate` and the :class:`~controller.tde.TimeDelayEstimator` delay line),
operation for operation, so the torques are the same bits. Vectorised per joint in numpy,
a loop over joints here: the numpy version makes ≈ 40 calls on 10-element arrays.

Common arguments: the six input arrays (n,) of ``JointController.step``; gains ``G``
(8, n): rows ``Kp, Ki, Kd, tau_max, alpha, c, K, delta`` (unused rows ignored); ``dt`` [s];
``integral`` (n,) [rad·s], updated in place. The TDE laws also take the delay line of
:class:`~controller.tde.TimeDelayEstimator` (``acc_line``, ``tau_line`` (m, n), ``meta``
(3,)), its ``F_hat`` and ``acc`` (n,) (written in place) and, for TDE-iPIDESMC, ``s`` (n,).

Each returns the applied torque (n,) [N·m] as a new array, or an empty array, with no
state changed, when an input (``ddy`` only where the law uses it) has the wrong shape or is
not finite, or the torque is not finite: the caller then runs the numpy law, which raises
the error.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller._jit import njit

__all__ = ["G_ROWS", "pid_step", "tde_ipid_step", "tde_ipidesmc_step"]

G_ROWS = ("Kp", "Ki", "Kd", "tau_max", "alpha", "c", "K", "delta")
"""Rows of the gain matrix ``G``."""


@njit
def _inputs_ok(n: int, y: NDArray[np.float64], dy: NDArray[np.float64],
               ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
               dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64],
               uses_ddy: bool) -> bool:
    """Shapes (n,) and finiteness as ``LawBase._check`` requires them."""
    for a in (y, dy, ddy, y_ref, dy_ref, ddy_ref):
        if a.shape[0] != n:
            return False
    for j in range(n):
        if not (math.isfinite(y[j]) and math.isfinite(dy[j]) and math.isfinite(y_ref[j])
                and math.isfinite(dy_ref[j]) and math.isfinite(ddy_ref[j])):
            return False
        if uses_ddy and not math.isfinite(ddy[j]):
            return False
    return True


@njit
def _max(a: float, b: float) -> float:
    """``np.maximum`` of two floats (NaN-propagating)."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return a if a >= b else b  # noqa: FURB136 - explicit: the kernels spell every comparison


@njit
def _min(a: float, b: float) -> float:
    """``np.minimum`` of two floats (NaN-propagating)."""
    if math.isnan(a) or math.isnan(b):
        return math.nan
    return a if a <= b else b  # noqa: FURB136 - explicit: the kernels spell every comparison


@njit
def _wind(u_old: float, u_new: float, tau_max: float) -> bool:
    """Conditional integration of ``LawBase._update_integral``: keep the old integral."""
    return abs(u_new) > tau_max and (u_new - u_old) * u_new > 0.0


@njit
def pid_step(y: NDArray[np.float64], dy: NDArray[np.float64], ddy: NDArray[np.float64],
             y_ref: NDArray[np.float64], dy_ref: NDArray[np.float64],
             ddy_ref: NDArray[np.float64], G: NDArray[np.float64], dt: float,
             integral: NDArray[np.float64]) -> NDArray[np.float64]:
    """One sample of :class:`~controller.PIDController` (see the module docstring)."""
    n = integral.shape[0]
    if not _inputs_ok(n, y, dy, ddy, y_ref, dy_ref, ddy_ref, False):
        return np.empty(0)
    u = np.empty(n)
    new_i = np.empty(n)
    for j in range(n):
        e = y_ref[j] - y[j]
        de = dy_ref[j] - dy[j]
        pd = G[0, j] * e + G[2, j] * de
        old = integral[j]
        new = old + e * dt
        u_old = pd + G[1, j] * old
        u_new = pd + G[1, j] * new
        tm = G[3, j]
        if _wind(u_old, u_new, tm):
            new_i[j], v = old, u_old
        else:
            new_i[j], v = new, u_new
        u[j] = _min(_max(v, -tm), tm)
        if not math.isfinite(u[j]):
            return np.empty(0)
    integral[:] = new_i
    return u


@njit
def _delay_line(ddy: NDArray[np.float64], acc_line: NDArray[np.float64],
                tau_line: NDArray[np.float64], meta: NDArray[np.int64],
                alpha: NDArray[np.float64], F_hat: NDArray[np.float64]) -> int:
    """F̂ = ÿ(t-ε) - α u(t-ε) (Eq. 23) into ``F_hat`` with the oldest entries after taking
    ``ddy``; the line itself is updated by :func:`_commit`. Returns the acceleration slot."""
    m = acc_line.shape[0]
    if meta[2] == 0:
        slot = -1  # fill
        head_a = meta[0]
    else:
        slot = meta[0]
        head_a = (meta[0] + 1) % m
    for j in range(F_hat.shape[0]):
        a_old = ddy[j] if (meta[2] == 0 or m == 1) else acc_line[head_a, j]
        tau_old = 0.0 if meta[2] == 0 else tau_line[meta[1], j]
        F_hat[j] = a_old - alpha[j] * tau_old
    return slot


@njit
def _commit(ddy: NDArray[np.float64], u: NDArray[np.float64], acc: NDArray[np.float64],
            acc_line: NDArray[np.float64], tau_line: NDArray[np.float64],
            meta: NDArray[np.int64], slot: int) -> None:
    """Take the sample into the delay line (``TimeDelayEstimator.estimate`` + ``record``)."""
    m = acc_line.shape[0]
    acc[:] = ddy
    if slot < 0:
        for i in range(m):
            acc_line[i] = ddy
            tau_line[i] = 0.0
        meta[2] = 1
    else:
        acc_line[slot] = ddy
        meta[0] = (slot + 1) % m
    tau_line[meta[1]] = u
    meta[1] = (meta[1] + 1) % m


@njit
def tde_ipid_step(y: NDArray[np.float64], dy: NDArray[np.float64], ddy: NDArray[np.float64],
                  y_ref: NDArray[np.float64], dy_ref: NDArray[np.float64],
                  ddy_ref: NDArray[np.float64], G: NDArray[np.float64], dt: float,
                  integral: NDArray[np.float64], acc_line: NDArray[np.float64],
                  tau_line: NDArray[np.float64], meta: NDArray[np.int64],
                  F_hat: NDArray[np.float64], acc: NDArray[np.float64]
                  ) -> NDArray[np.float64]:
    """One sample of :class:`~controller.TDEiPIDController`, Eq. (24)."""
    n = integral.shape[0]
    if not _inputs_ok(n, y, dy, ddy, y_ref, dy_ref, ddy_ref, True):
        return np.empty(0)
    F = np.empty(n)
    slot = _delay_line(ddy, acc_line, tau_line, meta, G[4], F)
    u = np.empty(n)
    new_i = np.empty(n)
    for j in range(n):
        e = y_ref[j] - y[j]
        de = dy_ref[j] - dy[j]
        a = G[4, j]
        base = -F[j] + ddy_ref[j] + G[0, j] * e + G[2, j] * de
        old = integral[j]
        new = old + e * dt
        u_old = (base + G[1, j] * old) / a
        u_new = (base + G[1, j] * new) / a
        tm = G[3, j]
        if _wind(u_old, u_new, tm):
            new_i[j], v = old, u_old
        else:
            new_i[j], v = new, u_new
        u[j] = _min(_max(v, -tm), tm)
        if not math.isfinite(u[j]):
            return np.empty(0)
    integral[:] = new_i
    F_hat[:] = F
    _commit(ddy, u, acc, acc_line, tau_line, meta, slot)
    return u


@njit
def tde_ipidesmc_step(y: NDArray[np.float64], dy: NDArray[np.float64],
                      ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
                      dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64],
                      G: NDArray[np.float64], dt: float, integral: NDArray[np.float64],
                      acc_line: NDArray[np.float64], tau_line: NDArray[np.float64],
                      meta: NDArray[np.int64], F_hat: NDArray[np.float64],
                      acc: NDArray[np.float64], s_out: NDArray[np.float64]
                      ) -> NDArray[np.float64]:
    """One sample of :class:`~controller.TDEiPIDESMCController`, Eq. (26), (29), (31),
    (33)-(34), (39); the sliding variable into ``s_out`` [rad/s]."""
    n = integral.shape[0]
    if not _inputs_ok(n, y, dy, ddy, y_ref, dy_ref, ddy_ref, True):
        return np.empty(0)
    F = np.empty(n)
    slot = _delay_line(ddy, acc_line, tau_line, meta, G[4], F)
    u = np.empty(n)
    new_i = np.empty(n)
    s_new = np.empty(n)
    for j in range(n):
        e = y_ref[j] - y[j]
        de = dy_ref[j] - dy[j]
        a, c = G[4, j], G[5, j]
        s = c * e + de  # Eq. (29)
        s_new[j] = s
        u_sw = G[6, j] * _min(_max(s / G[7, j], -1.0), 1.0) / a  # Eq. (33), (39)
        pd = G[0, j] * e + G[2, j] * de
        old = integral[j]
        new = old + e * dt
        u_pid = pd + G[1, j] * old
        u_old = -(F[j] - ddy_ref[j] - u_pid) / a + ((c * de - u_pid) / a + u_sw)
        u_pid = pd + G[1, j] * new
        u_new = -(F[j] - ddy_ref[j] - u_pid) / a + ((c * de - u_pid) / a + u_sw)
        tm = G[3, j]
        if _wind(u_old, u_new, tm):
            new_i[j], v = old, u_old
        else:
            new_i[j], v = new, u_new
        u[j] = _min(_max(v, -tm), tm)
        if not math.isfinite(u[j]):
            return np.empty(0)
    integral[:] = new_i
    F_hat[:] = F
    s_out[:] = s_new
    _commit(ddy, u, acc, acc_line, tau_line, meta, slot)
    return u

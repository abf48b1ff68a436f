"""The compiled step of the three control laws (private): PID, TDE-iPID, TDE-iPIDESMC.

:func:`law_step` is the one implementation of each law's sample, called by
:meth:`controller._base.LawBase.step`; ``tests/controller/reference_laws.py`` keeps the
numpy form of the equations as the oracle it is checked against (to 1e-12 per step).

Arguments: the law (:data:`PID`, :data:`TDE_IPID`, :data:`TDE_IPIDESMC`), the six input
arrays (n,) of ``JointController.step``, the gains ``G`` (8, n) (rows :data:`G_ROWS`,
unused rows ignored), the sample period ``dt`` [s], the law's memory ``mem`` (rows of
:func:`memory_rows`) and ``meta`` (9,) (:data:`META`), and ``u`` (n,), which receives the
torque [N·m].

Units: SI (rad, s, N·m); α in rad/(s²·N·m).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller._jit import njit

__all__ = ["G_ROWS", "META", "PID", "TDE_IPID", "TDE_IPIDESMC", "law_step", "memory_rows"]

PID, TDE_IPID, TDE_IPIDESMC = 0, 1, 2
"""Law identifiers of :func:`law_step`."""

G_ROWS = ("Kp", "Ki", "Kd", "tau_max", "alpha", "c", "K", "delta")
"""Rows of the gain matrix ``G``."""

META = ("oldest_acc", "oldest_tau", "filled", "has_dy_last", "estimate_ddy", "delay",
        "window_head", "window_count", "window")
"""Entries of ``meta`` (int64): the delay line's oldest acceleration and torque slots, 1 once
the line is filled, 1 once a velocity is remembered, 1 when the acceleration is the
backward difference of the velocity (``estimate_ddy``), the delay line's length m
(``eps_steps``), and the estimate window's next slot, how many of its w slots hold an
estimate, and w (``tde_window`` in samples; 1: no window)."""


_ROW_NAMES = ("dy_last", "F_hat", "acc_now", "integral", "s")


@njit
def _rows(m: int, w: int) -> tuple[int, int, int, int, int, int, int]:
    """Rows ``dy_last, F_hat, acc_now, integral, s`` of the memory for a delay line of ``m``
    samples (after the two ring buffers of m rows each), the first row of the estimate
    window's ring of ``w`` rows (after them), and the memory's row count."""
    return 2 * m, 2 * m + 1, 2 * m + 2, 2 * m + 3, 2 * m + 4, 2 * m + 5, 2 * m + 5 + w


def memory_rows(eps_steps: int, window: int = 1) -> dict[str, int]:
    """First row of each part of the memory ``mem`` for a delay of ``m = eps_steps``
    periods and an estimate window of ``window`` samples, and its row count under
    ``"size"``.

    ``acc``/``tau``: the ring buffers of the last m accelerations [rad/s²] and applied
    torques [N·m] (Eq. 23); ``dy_last`` [rad/s]; ``F_hat`` [rad/s²] and ``acc_now``
    [rad/s²], the last estimate and acceleration; ``integral`` [rad·s]; ``s`` [rad/s], the
    sliding variable (TDE-iPIDESMC); ``window``: the last w per-sample estimates [rad/s²].
    """
    m, w = int(eps_steps), int(window)
    *single, ring, size = _rows(m, w)
    return {"acc": 0, "tau": m, **dict(zip(_ROW_NAMES, single, strict=True)),
            "window": ring, "size": size}


@njit
def _inputs_ok(n: int, y: NDArray[np.float64], dy: NDArray[np.float64],
               ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
               dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64],
               uses_ddy: bool) -> bool:
    """Shapes (n,) and finiteness (``ddy`` only where the law reads it)."""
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
def _sat(x: float, lim: float) -> float:
    """``x`` clipped to ±``lim`` (NaN-propagating)."""
    if math.isnan(x):
        return math.nan
    x = x if x >= -lim else -lim  # noqa: FURB136 - explicit: NaN handled above
    return x if x <= lim else lim  # noqa: FURB136


@njit
def _unsat(law: int, G: NDArray[np.float64], j: int, e: float, de: float, F: float,
           ddy_ref: float, integral: float, u_sw: float) -> float:
    """Unsaturated torque of joint ``j`` [N·m] for the error integral ``integral``.

    PID: :math:`K_p e + K_D \\dot e + K_I \\int e`; TDE-iPID, Eq. (24):
    :math:`(-\\hat F + \\ddot y_d + K_p e + K_D \\dot e + K_I \\int e)/\\alpha`;
    TDE-iPIDESMC, Eq. (26) with (31), (34): :math:`-(\\hat F - \\ddot y_d - u_{PID})/\\alpha
    + ((c \\dot e - u_{PID})/\\alpha + u_{sw})`.
    """
    if law == TDE_IPID:
        return (-F + ddy_ref + G[0, j] * e + G[2, j] * de + G[1, j] * integral) / G[4, j]
    u_pid = G[0, j] * e + G[2, j] * de + G[1, j] * integral
    if law == PID:
        return u_pid
    a = G[4, j]
    return -(F - ddy_ref - u_pid) / a + ((G[5, j] * de - u_pid) / a + u_sw)


@njit
def law_step(law: int, y: NDArray[np.float64], dy: NDArray[np.float64],
             ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
             dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64],
             G: NDArray[np.float64], dt: float, mem: NDArray[np.float64],
             meta: NDArray[np.int64], u: NDArray[np.float64]) -> int:
    """One sample of a law: torque into ``u`` (n,) [N·m], memory updated in place.

    Returns 0; -1 when an input has the wrong length or is not finite; ``j + 1`` when the
    torque of joint ``j`` is not finite (``u[j]`` holds it). The memory is unchanged unless
    0 is returned.

    The integral uses conditional integration (anti-windup): on a joint whose unsaturated
    torque with the advanced integral exceeds ``tau_max``, the integral keeps its old value
    when the advance moved the torque further towards that limit. The TDE laws take
    F̂ = ÿ(t-ε) - α u(t-ε) (Eq. 23) from the oldest entries of the delay line and then
    store this sample's acceleration and the *applied* (saturated) torque. With a window
    of w > 1 samples the estimate used is the mean of the last w such per-sample estimates
    (fewer at the start): a moving average of F̂, which with ``estimate_ddy`` and m = 1 is
    ``(dy_k - dy_{k-w})/(w dt) - α mean(u_{k-1}, ..., u_{k-w})``.
    """
    n = u.shape[0]
    tde = law != PID
    est = meta[4] != 0
    if not _inputs_ok(n, y, dy, ddy, y_ref, dy_ref, ddy_ref, tde and not est):
        return -1
    m = meta[5]
    w = max(1, meta[8])
    r_dy, r_F, r_acc, r_int, r_s, r_win, _ = _rows(m, w)
    acc = np.zeros(n)
    F = np.zeros(n)
    slot = 0
    if tde:
        for j in range(n):
            if not est:
                acc[j] = ddy[j]
            elif meta[3] != 0:  # backward difference of the velocity (0 at the first sample)
                acc[j] = (dy[j] - mem[r_dy, j]) / dt
        if meta[2] == 0:  # first sample: the line is filled with it
            slot = -1
        else:
            slot = meta[0]
        for j in range(n):
            if meta[2] == 0 or m == 1:
                a_old, tau_old = acc[j], 0.0 if meta[2] == 0 else mem[m + meta[1], j]
            else:
                a_old, tau_old = mem[(meta[0] + 1) % m, j], mem[m + meta[1], j]
            F[j] = a_old - G[4, j] * tau_old
    F_one = F.copy() if w > 1 else F  # this sample's estimate, before the window's mean
    if tde and w > 1:
        full = meta[7] >= w
        count = w if full else meta[7] + 1
        # oldest first, this sample's last (full: the slot it overwrites is left out)
        first, kept = (meta[6] + 1, w - 1) if full else (0, meta[7])
        for j in range(n):
            total = 0.0
            for i in range(kept):
                total += mem[r_win + (first + i) % w, j]
            F[j] = (total + F_one[j]) / count
    new_i = np.empty(n)
    s_new = np.zeros(n)
    for j in range(n):
        e = y_ref[j] - y[j]
        de = dy_ref[j] - dy[j]
        u_sw = 0.0
        if law == TDE_IPIDESMC:
            s_new[j] = G[5, j] * e + de  # Eq. (29)
            u_sw = G[6, j] * _sat(s_new[j] / G[7, j], 1.0) / G[4, j]  # Eq. (33), (39)
        old = mem[r_int, j]
        new = old + e * dt
        u_old = _unsat(law, G, j, e, de, F[j], ddy_ref[j], old, u_sw)
        u_new = _unsat(law, G, j, e, de, F[j], ddy_ref[j], new, u_sw)
        tm = G[3, j]
        if abs(u_new) > tm and (u_new - u_old) * u_new > 0.0:  # winds up: keep the old
            new_i[j], v = old, u_old
        else:
            new_i[j], v = new, u_new
        u[j] = _sat(v, tm)
        if not math.isfinite(u[j]):
            return j + 1
    mem[r_int] = new_i
    if tde:
        mem[r_F] = F
        mem[r_acc] = acc
        if law == TDE_IPIDESMC:
            mem[r_s] = s_new
        if slot < 0:
            for i in range(m):
                mem[i] = acc
                mem[m + i] = 0.0
            meta[2] = 1
        else:
            mem[slot] = acc
            meta[0] = (slot + 1) % m
        mem[m + meta[1]] = u
        meta[1] = (meta[1] + 1) % m
        mem[r_dy] = dy
        meta[3] = 1
        if w > 1:
            mem[r_win + meta[6]] = F_one
            meta[6] = (meta[6] + 1) % w
            if meta[7] < w:
                meta[7] += 1
    return 0

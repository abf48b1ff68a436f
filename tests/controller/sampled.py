"""Sampled-data closed loop for the controller tests: scipy plant, zero-order-hold torque.

At every sample ``t_k = k·dt`` the controller reads the plant's angle, velocity and the
acceleration produced by the torque held over the previous period (evaluated at ``t_k``),
returns ``u_k``, and the plant is integrated over ``[t_k, t_{k+1}]`` with ``u_k`` held by
``scipy.integrate.solve_ivp`` (DOP853, tight tolerances).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

__all__ = ["Trace", "simulate"]

Rhs = Callable[[float, NDArray[np.float64], NDArray[np.float64]], NDArray[np.float64]]
Ref = Callable[[float], tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]]


@dataclass
class Trace:
    """Samples of one closed-loop run (rows = samples k)."""

    t: NDArray[np.float64]  # [s]
    y: NDArray[np.float64]  # [rad]
    dy: NDArray[np.float64]  # [rad/s]
    ddy: NDArray[np.float64]  # [rad/s²]
    y_ref: NDArray[np.float64]
    dy_ref: NDArray[np.float64]
    u: NDArray[np.float64]  # [N·m]
    extra: NDArray[np.float64]  # whatever `probe(ctrl)` returned per sample

    @property
    def e(self) -> NDArray[np.float64]:
        """Tracking error y_ref - y [rad]."""
        return self.y_ref - self.y


def simulate(ctrl: object, rhs: Rhs, x0: NDArray[np.float64], ref: Ref, *, dt: float,
             n_steps: int, probe: Callable[[object], NDArray[np.float64]] | None = None,
             rtol: float = 1e-10, atol: float = 1e-12) -> Trace:
    """Run ``ctrl`` (a JointController) on the plant ``dx/dt = rhs(t, x, u)``.

    ``x = [q, dq]`` with ``n = len(x0)//2`` joints; ``ref(t) -> (y_d, dy_d, ddy_d)``.
    """
    n = len(x0) // 2
    x = np.array(x0, dtype=float)
    u_prev = np.zeros(n)
    rows: dict[str, list[NDArray[np.float64]]] = {k: [] for k in
                                                  ("y", "dy", "ddy", "yr", "dyr", "u", "ex")}
    ts = np.arange(n_steps) * dt
    for k in range(n_steps):
        t = k * dt
        ddy = rhs(t, x, u_prev)[n:]
        y_d, dy_d, ddy_d = ref(t)
        u = np.asarray(ctrl.step(t, x[:n], x[n:], ddy, y_d, dy_d, ddy_d))  # type: ignore[attr-defined]
        for key, v in (("y", x[:n]), ("dy", x[n:]), ("ddy", ddy), ("yr", y_d), ("dyr", dy_d),
                       ("u", u)):
            rows[key].append(np.array(v, dtype=float))
        rows["ex"].append(np.atleast_1d(probe(ctrl)) if probe else np.zeros(0))
        sol = solve_ivp(rhs, (t, t + dt), x, method="DOP853", args=(u,), rtol=rtol,
                        atol=atol)
        x = sol.y[:, -1]
        u_prev = u
    return Trace(ts, *(np.array(rows[k]) for k in ("y", "dy", "ddy", "yr", "dyr", "u", "ex")))

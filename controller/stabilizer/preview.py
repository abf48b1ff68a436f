"""Cart-table ZMP preview control (Kajita et al. 2003): a CoM path whose ZMP follows a reference.

The linear inverted pendulum / cart-table model of the CoM at constant height ``z_c``,

.. math::

    p = c - \\frac{z_c}{g}\\,\\ddot c ,

is discretised with the jerk as input (state ``[c, ċ, c̈]``, period ``dt``), augmented with
the integral of the ZMP error, and the optimal preview gains come from the discrete
algebraic Riccati equation (:func:`scipy.linalg.solve_discrete_are`). Each horizontal axis
is solved independently. Pure numpy/scipy, no I/O.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["preview_com", "preview_gains"]

GRAVITY = 9.81
"""Gravitational acceleration [m/s²] (the planner's value)."""


def preview_gains(dt: float, z_c: float, horizon: float, *, q_e: float = 1.0,
                  r: float = 1e-6, g: float = GRAVITY
                  ) -> tuple[NDArray[np.float64], NDArray[np.float64], float,
                             NDArray[np.float64]]:
    """Preview-control gains of the cart-table model.

    Parameters
    ----------
    dt : float
        Sample period [s].
    z_c : float
        CoM height above the ground [m].
    horizon : float
        Preview horizon [s].
    q_e, r : float
        Weights of the ZMP error [1/m²] and of the jerk [s⁶/m²].
    g : float
        Gravity [m/s²].

    Returns
    -------
    A : (3, 3) ndarray, B : (3,) ndarray, K_i : float, K_x : (3,) ndarray, plus
    the preview gains ``G_p`` as the last element (shape (n_preview,)).
    """
    A = np.array([[1.0, dt, dt * dt / 2.0], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
    B = np.array([dt ** 3 / 6.0, dt * dt / 2.0, dt])
    C = np.array([1.0, 0.0, -z_c / g])
    # augmented system: [e_sum; x]
    Aa = np.zeros((4, 4))
    Aa[0, 0] = 1.0
    Aa[0, 1:] = C @ A
    Aa[1:, 1:] = A
    Ba = np.concatenate(([C @ B], B))[:, None]
    Qa = np.zeros((4, 4))
    Qa[0, 0] = q_e
    from scipy.linalg import solve_discrete_are  # here: a reused reference needs no scipy

    P = solve_discrete_are(Aa, Ba, Qa, np.array([[r]]))
    S = float((r + Ba.T @ P @ Ba)[0, 0])
    K = (Ba.T @ P @ Aa / S).ravel()
    K_i, K_x = float(K[0]), K[1:]
    n = round(horizon / dt)
    Ac = Aa - Ba @ K[None, :]
    I_t = np.array([1.0, 0.0, 0.0, 0.0])
    X = -Ac.T @ P @ I_t
    G_p = np.empty(n)
    G_p[0] = -K_i
    for j in range(1, n):
        G_p[j] = float((Ba.T @ X)[0]) / S
        X = Ac.T @ X
    return A, B, K_i, np.concatenate((K_x, G_p))


def preview_com(zmp_ref: ArrayLike, dt: float, z_c: float, horizon: float = 1.6,
                c0: ArrayLike | None = None, g: float = GRAVITY) -> NDArray[np.float64]:
    """CoM positions whose cart-table ZMP tracks ``zmp_ref`` (preview control).

    Parameters
    ----------
    zmp_ref : (N, d) array_like [m]
        Reference ZMP per sample (``d`` horizontal axes, solved independently).
    dt : float
        Sample period [s].
    z_c : float
        CoM height [m].
    horizon : float
        Preview horizon [s]; the reference is held at its last value beyond the end.
    c0 : (d,) array_like [m], optional
        Initial CoM (at rest); ``zmp_ref[0]`` by default.

    Returns
    -------
    c : (N, d) ndarray [m]
    """
    p = np.atleast_2d(np.asarray(zmp_ref, dtype=float))
    n, d = p.shape
    A, B, K_i, gains = preview_gains(dt, z_c, horizon, g=g)
    K_x, G_p = gains[:3], gains[3:]
    m = G_p.size
    C = np.array([1.0, 0.0, -z_c / g])
    pad = np.vstack([p, np.repeat(p[-1:], m, axis=0)])
    # preview term sum_j G_p[j] p_ref[k + j] for every k (j = 1..m-1 future samples)
    out = np.empty((n, d))
    G = G_p.copy()
    G[0] = 0.0  # the integral gain is applied separately
    for axis in range(d):
        future = np.correlate(pad[:, axis], G, mode="valid")[:n]
        x = np.array([p[0, axis] if c0 is None else float(np.asarray(c0)[axis]), 0.0, 0.0])
        e_sum = 0.0
        col = out[:, axis]
        for k in range(n):
            col[k] = x[0]
            e_sum += float(C @ x) - p[k, axis]
            u = -K_i * e_sum - float(K_x @ x) - future[k]
            x = A @ x + B * u
    return out

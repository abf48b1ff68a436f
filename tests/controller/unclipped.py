"""TDE-iPIDESMC's command before the torque clip, recomputed from a recorded run.

The law clips its torque to ``±tau_max``, so a recorded ``controller.u`` within the limits
proves nothing. This module recomputes the unclipped command from the recorded signals
with the paper's closed form, Eq. (38),

.. math::

    u = \\frac{-(\\hat F - \\ddot y_d) + c\\,\\dot e + (E + \\eta)\\,\\mathrm{sat}(s/\\Delta)}
             {\\alpha}, \\qquad \\hat F_k = \\ddot y_k - \\alpha\\,u_{k-1}, \\qquad
    s = c\\,e + \\dot e,

(ε = one period; ``u_{k-1}`` the recorded, applied torque, 0 before the first sample;
``ÿ_k`` the measured ``plant.ddq`` or, with ``estimate_ddy``, the recorded velocity
differenced over one period, 0 at the first sample; with ``tde_window`` spanning w periods,
F̂ the mean of the last w such estimates, fewer at the start), independently of the
controller's composed form Eq. (26)/(34), its delay line and its anti-windup integral (the
iPID terms cancel in Eq. 38).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller.config import TDEiPIDESMCConfig

__all__ = ["esmc_unclipped"]


def _joints(rec: np.ndarray, prefix: str, n: int) -> NDArray[np.float64]:
    return np.column_stack([np.asarray(rec[f"{prefix}[{i}]"], dtype=float)
                            for i in range(1, n + 1)])


def esmc_unclipped(rec: np.ndarray, config: TDEiPIDESMCConfig, ref: str
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Unclipped Eq. (38) command and recorded torque of a TDE-iPIDESMC run.

    Parameters
    ----------
    rec : structured ndarray
        ``results.csv`` of a run at one recorded row per control period whose controller
        reads ``plant.q``, ``plant.dq``, ``plant.ddq`` (``eps_steps = 1``) and the references
        ``{ref}.q_ref``, ``{ref}.dq_ref``, ``{ref}.ddq_ref`` of the same row.
    config : TDEiPIDESMCConfig
        The law's configuration (``dt``, ``alpha``, ``c``, ``E``, ``eta``, ``delta``,
        ``estimate_ddy``, ``tde_window``).
    ref : str
        Component feeding the controller's references (``"stabilizer"``, ``"reference"``).

    Returns
    -------
    u_unclipped, u : (N, n) ndarray [N·m]
    """
    if config.eps_steps != 1:
        raise ValueError("esmc_unclipped: only eps_steps = 1")
    n = config.n_joints
    y, dy, ddy = (_joints(rec, f"plant.{v}", n) for v in ("q", "dq", "ddq"))
    if config.estimate_ddy:  # the backward velocity difference over one period
        ddy = np.vstack([np.zeros((1, n)), np.diff(dy, axis=0) / config.dt])
    y_d, dy_d, ddy_d = (_joints(rec, f"{ref}.{v}", n) for v in ("q_ref", "dq_ref", "ddq_ref"))
    u = _joints(rec, "controller.u", n)
    alpha, c = np.asarray(config.alpha), np.asarray(config.c)
    gain = np.asarray(config.E) + np.asarray(config.eta)  # E + η [rad/s²]
    u_prev = np.vstack([np.zeros((1, n)), u[:-1]])
    F_one = ddy - alpha * u_prev  # Eq. (23) [rad/s²]
    w = max(1, round(config.tde_window / config.dt))  # the estimate window [samples]
    total, count = np.zeros_like(F_one), np.zeros((len(F_one), 1))
    for lag in range(w - 1, -1, -1):  # summed oldest first, as the law does
        total[lag:] += F_one[:len(F_one) - lag]
        count[lag:] += 1.0
    F_hat = total / count
    e, de = y_d - y, dy_d - dy
    s = c * e + de  # Eq. (29) [rad/s]
    sat = np.clip(s / np.asarray(config.delta), -1.0, 1.0)  # Eq. (39)
    return (-(F_hat - ddy_d) + c * de + gain * sat) / alpha, u

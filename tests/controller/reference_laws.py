"""The three control laws in numpy, the paper's equations as written (test oracle).

The product runs one compiled implementation (:func:`controller._law_kernels.law_step`);
this module writes the same laws vectorised over joints, from the equations and not from
the kernel, so the kernel can be checked against it to 1e-12 per step:

- PID: ``u = sat(K_p e + K_I ∫e + K_D ė)``;
- TDE-iPID, Eq. (23)-(24): ``u = -(F̂ - ÿ_d - (K_p e + K_I ∫e + K_D ė))/α``;
- TDE-iPIDESMC, Eq. (26), (29), (31), (33)-(34), (39);

with F̂ = ÿ(t-ε) - α u(t-ε) from a delay line of the *applied* torques, saturation at
``tau_max`` and conditional-integration anti-windup. The configuration is the product's
(:func:`controller.make_config`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller.config import PIDConfig, TDEiPIDConfig, TDEiPIDESMCConfig

__all__ = ["ReferenceLaw"]


class ReferenceLaw:
    """One of the three laws from its configuration (the type of ``config`` says which).

    Parameters
    ----------
    config : PIDConfig | TDEiPIDConfig | TDEiPIDESMCConfig
    """

    def __init__(self, config: PIDConfig) -> None:
        self.config = config
        self.kind = ("tde-ipidesmc" if isinstance(config, TDEiPIDESMCConfig)
                     else "tde-ipid" if isinstance(config, TDEiPIDConfig) else "pid")
        n = config.n_joints
        self.Kp, self.Ki, self.Kd = (np.asarray(g, dtype=float)
                                     for g in (config.Kp, config.Ki, config.Kd))
        self.tau_max = np.asarray(config.tau_max, dtype=float)
        self.dt = config.dt
        self.integral = np.zeros(n)  # [rad·s]
        self.F_hat = np.zeros(n)  # [rad/s²]
        self.s = np.zeros(n)  # [rad/s]
        if self.kind != "pid":
            self.alpha = np.asarray(config.alpha, dtype=float)
            m = config.eps_steps
            self.acc_line: list[NDArray[np.float64]] = []  # newest last [rad/s²]
            self.tau_line: list[NDArray[np.float64]] = [np.zeros(n)] * m  # newest last
            self.m = m
            self.dy_last: NDArray[np.float64] | None = None
            # the estimate window: the last w per-sample estimates, newest last
            self.w = max(1, round(config.tde_window / config.dt))
            self.F_line: list[NDArray[np.float64]] = []
        if self.kind == "tde-ipidesmc":
            self.c = np.asarray(config.c, dtype=float)
            self.K = np.asarray(config.K, dtype=float)
            self.delta = np.asarray(config.delta, dtype=float)

    def _estimate(self, ddy: NDArray[np.float64], dy: NDArray[np.float64]
                  ) -> NDArray[np.float64]:
        """F̂ = ÿ_{k-m+1} - α u_{k-m} (Eq. 23; missing samples: the first ÿ, zero torque),
        averaged over the last w samples' such estimates (``tde_window``)."""
        if self.config.estimate_ddy:
            acc = np.zeros_like(dy) if self.dy_last is None else (dy - self.dy_last) / self.dt
            self.dy_last = dy.copy()
        else:
            acc = ddy.copy()
        if not self.acc_line:
            self.acc_line = [acc] * self.m
        else:
            self.acc_line = [*self.acc_line[1:], acc]
        F_one = self.acc_line[0] - self.alpha * self.tau_line[0]
        self.F_line = [*self.F_line, F_one][-self.w:]  # the window (fewer at first)
        return np.mean(self.F_line, axis=0)

    def step(self, y, dy, ddy, y_ref, dy_ref, ddy_ref) -> NDArray[np.float64]:
        """Applied torque [N·m] of one sample (inputs (n,) [rad, rad/s, rad/s²])."""
        y, dy, ddy, y_ref, dy_ref, ddy_ref = (np.asarray(a, dtype=float)
                                              for a in (y, dy, ddy, y_ref, dy_ref, ddy_ref))
        e, de = y_ref - y, dy_ref - dy
        pd = self.Kp * e + self.Kd * de
        if self.kind == "pid":
            def torque(i):
                return pd + self.Ki * i
        else:
            F = self._estimate(ddy, dy)
            self.F_hat = F
            a = self.alpha
            if self.kind == "tde-ipid":
                def torque(i):
                    return (-F + ddy_ref + pd + self.Ki * i) / a
            else:
                self.s = self.c * e + de  # Eq. (29)
                u_sw = self.K * np.clip(self.s / self.delta, -1.0, 1.0) / a  # Eq. (33), (39)

                def torque(i):
                    u_pid = pd + self.Ki * i
                    return -(F - ddy_ref - u_pid) / a + ((self.c * de - u_pid) / a + u_sw)
        old, new = self.integral, self.integral + e * self.dt
        u_old, u_new = torque(old), torque(new)
        winds_up = (np.abs(u_new) > self.tau_max) & ((u_new - u_old) * u_new > 0.0)
        self.integral = np.where(winds_up, old, new)
        u = np.clip(np.where(winds_up, u_old, u_new), -self.tau_max, self.tau_max)
        if self.kind != "pid":
            self.tau_line = [*self.tau_line[1:], u]
        return u

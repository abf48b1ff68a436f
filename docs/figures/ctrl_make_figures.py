"""Make the figures of the docs' "Joint controllers" page (run from the repo root).

    python docs/figures/ctrl_make_figures.py

Writes docs/figures/ctrl_tde_boundary.png, ctrl_arm_tracking.png, ctrl_esmc_reaching.png
and prints the numbers quoted on that page (docs/controllers.md). Uses the scipy test plants of
tests/controller (sampled-data loop, zero-order hold, DOP853).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from controller import (
    KINDS,
    TDEiPIDConfig,
    TDEiPIDController,
    TDEiPIDESMCConfig,
    TDEiPIDESMCController,
    make_controller,
)
from tests.controller import arm2
from tests.controller.sampled import simulate

OUT = ROOT / "docs" / "figures"


def tde_boundary() -> None:
    """Peak torque after 0.4 s on a pendulum vs nominal inertia / true inertia."""
    J = 0.8 * 0.5**2

    def plant(t, x, u):
        return np.array([x[1], (u[0] - 0.8 * 9.81 * 0.5 * np.sin(x[0])) / J])

    def ref(t):
        return (np.array([0.2 * np.sin(3 * t)]), np.array([0.6 * np.cos(3 * t)]),
                np.array([-1.8 * np.sin(3 * t)]))

    ratios = np.round(np.arange(1.5, 2.31, 0.05), 3)
    peaks = []
    for r in ratios:
        ctrl = TDEiPIDController(TDEiPIDConfig(dt=1e-3, Kp=(400.0,), Ki=(0.0,), Kd=(40.0,),
                                               tau_max=(np.inf,), alpha=(1.0 / (r * J),)))
        tr = simulate(ctrl, plant, np.zeros(2), ref, dt=1e-3, n_steps=400, rtol=1e-9,
                      atol=1e-11)
        peaks.append(np.max(np.abs(tr.u[-50:])))
    peaks = np.array(peaks)
    stable = ratios[peaks < 10.0]
    print(f"pendulum: stable up to M̄/J = {stable.max():.2f}, unstable from "
          f"{ratios[peaks >= 10.0].min():.2f}")
    fig, ax = plt.subplots(figsize=(5.5, 3.2))
    ax.semilogy(ratios, peaks, "o-")
    ax.axvline(2.0, color="k", ls="--", lw=1, label="bound 1/α = 2J")
    ax.set_xlabel("nominal inertia / true inertia  (1/α)/J  [-]")
    ax.set_ylabel("peak |u| over the last 50 ms [N·m]")
    ax.set_title("TDE-iPID on a pendulum: stability boundary (dt = 1 ms)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "ctrl_tde_boundary.png", dpi=110)


def arm_tracking() -> None:
    """Tracking error and torque of the three laws on the coupled 2-DOF arm."""
    def ref(t):
        return (np.array([0.5 * np.sin(2 * t), 0.8 * np.sin(3 * t)]),
                np.array([1.0 * np.cos(2 * t), 2.4 * np.cos(3 * t)]),
                np.array([-2.0 * np.sin(2 * t), -7.2 * np.sin(3 * t)]))

    q2 = np.linspace(-np.pi, np.pi, 361)
    m_eff = np.min([1.0 / np.diag(np.linalg.inv(arm2.mass_matrix(np.array([0.0, a]))))
                    for a in q2], axis=0)
    alpha = 3.0 / (2.0 * m_eff)
    x0 = np.concatenate(ref(0.0)[:2])
    fig, axes = plt.subplots(2, 2, figsize=(9, 5.5), sharex=True)
    print("2-DOF arm, bandwidth 20 rad/s, alpha =", np.round(alpha, 3))
    for kind in KINDS:
        ctrl = make_controller(kind, dt=1e-3, n_joints=2,
                               overrides={"alpha": list(alpha), "bandwidth": 20.0})
        tr = simulate(ctrl, arm2.rhs, x0, ref, dt=1e-3, n_steps=1500, rtol=1e-8, atol=1e-10)
        rms = np.sqrt(np.mean(tr.e**2, axis=0))
        peak = np.max(np.abs(tr.u), axis=0)
        print(f"  {kind:13s} RMS error [mrad] {np.round(rms * 1e3, 4)}  "
              f"peak torque [N·m] {np.round(peak, 2)}")
        for j in range(2):
            axes[0, j].semilogy(tr.t, np.abs(tr.e[:, j]) + 1e-9, label=kind, lw=1)
            axes[1, j].plot(tr.t, tr.u[:, j], label=kind, lw=1)
    for j in range(2):
        axes[0, j].set_title(f"joint {j + 1}")
        axes[0, j].set_ylabel("|e| [rad]")
        axes[1, j].set_ylabel("u [N·m]")
        axes[1, j].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Coupled 2-DOF arm with gravity, same tuning procedure (λ = 20 rad/s)")
    fig.tight_layout()
    fig.savefig(OUT / "ctrl_arm_tracking.png", dpi=100)


def esmc_reaching() -> None:
    """Sliding variable s(t) entering the boundary layer under a disturbance TDE misses."""
    a0, lam, dt = 2.0, 20.0, 1e-3

    def plant(t, x, u):
        return np.array([x[1], 20.0 * np.sin(2 * np.pi * 5.0 * t) + a0 * u[0]])

    def ref(t):
        return (np.array([0.3 * np.sin(2 * t)]), np.array([0.6 * np.cos(2 * t)]),
                np.array([-1.2 * np.sin(2 * t)]))

    delta = 0.15
    esmc = TDEiPIDESMCController(TDEiPIDESMCConfig(
        dt=dt, Kp=(3 * lam**2,), Ki=(lam**3,), Kd=(3 * lam,), tau_max=(np.inf,), alpha=(a0,),
        eps_steps=10, c=(lam,), E=(10.0,), eta=(5.0,), delta=(delta,)))
    ipid = TDEiPIDController(TDEiPIDConfig(
        dt=dt, Kp=(3 * lam**2,), Ki=(lam**3,), Kd=(3 * lam,), tau_max=(np.inf,), alpha=(a0,),
        eps_steps=10))
    tr = simulate(esmc, plant, np.array([-0.2, 0.0]), ref, dt=dt, n_steps=1500,
                  probe=lambda c: c.s.copy())
    tr_i = simulate(ipid, plant, np.array([-0.2, 0.0]), ref, dt=dt, n_steps=1500)
    s = tr.extra[:, 0]
    s_i = lam * tr_i.e[:, 0] + (tr_i.dy_ref[:, 0] - tr_i.dy[:, 0])
    k = int(np.argmax(np.abs(s) <= delta))
    print(f"ESMC: |s0| = {abs(s[0]):.2f} rad/s enters |s| <= {delta} at t = {tr.t[k]:.3f} s "
          f"(bound (|s0|-Δ)/η = {(abs(s[0]) - delta) / 5.0:.3f} s); RMS e after 0.5 s: "
          f"ESMC {np.sqrt(np.mean(tr.e[500:, 0]**2)) * 1e3:.3f} mrad, "
          f"TDE-iPID {np.sqrt(np.mean(tr_i.e[500:, 0]**2)) * 1e3:.3f} mrad")
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(tr.t, s, label="TDE-iPIDESMC  s = c e + ė", lw=1)
    ax.plot(tr_i.t, s_i, label="TDE-iPID (same c e + ė)", lw=1, alpha=0.7)
    ax.axhspan(-delta, delta, color="0.85", label="boundary layer ±Δ")
    ax.set_ylim(-1.0, 1.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("s [rad/s]")
    ax.set_title("Reaching the boundary layer (ε = 10 ms, 5 Hz disturbance)")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(OUT / "ctrl_esmc_reaching.png", dpi=110)


if __name__ == "__main__":
    tde_boundary()
    arm_tracking()
    esmc_reaching()

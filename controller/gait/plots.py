"""The paper's gait figures from a :class:`~controller.gait.planner.GaitPlan` (PNG, Agg).

- Fig. 7: ankle X and Z vs time (both legs).
- Fig. 8: hip X, Y, Z vs time.
- Fig. 9: a sagittal stick figure over two periods, and the planned ZMP inside the
  support polygons (top view).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from controller.gait.footsteps import terrain_height
from controller.gait.kinematics import knee_positions
from controller.gait.planner import GaitPlan
from plant_fmu.params import ExoParams

__all__ = ["plot_ankles", "plot_hip", "plot_stick_and_zmp", "write_figures"]


def plot_ankles(plan: GaitPlan, path: str | Path) -> Path:
    """Fig. 7: ankle x and z [m] vs time [s]; returns the PNG path."""
    fig, ax = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    for a, label in ((plan.ankle_left, "left"), (plan.ankle_right, "right")):
        ax[0].plot(plan.t, a[:, 0], label=f"{label} ankle")
        ax[1].plot(plan.t, a[:, 2], label=f"{label} ankle")
    ax[0].set_ylabel("X [m]")
    ax[1].set_ylabel("Z [m]")
    ax[1].set_xlabel("t [s]")
    ax[0].legend(loc="upper left")
    ax[0].set_title("Fig. 7 - ankle trajectories")
    for a in ax:
        a.grid(alpha=0.3)
    return _save(fig, path)


def plot_hip(plan: GaitPlan, path: str | Path) -> Path:
    """Fig. 8: hip x, y, z [m] vs time [s]; returns the PNG path."""
    fig, ax = plt.subplots(3, 1, figsize=(7, 6), sharex=True)
    for i, name in enumerate("XYZ"):
        ax[i].plot(plan.t, plan.hip[:, i], label="hip")
        ax[i].set_ylabel(f"{name} [m]")
        ax[i].grid(alpha=0.3)
    ax[1].plot(plan.t, plan.zmp[:, 1], lw=0.8, alpha=0.7, label="planned ZMP")
    ax[1].plot(plan.t, plan.com[:, 1], lw=0.8, label="CoM")
    ax[1].legend(loc="upper right", fontsize=8)
    ax[2].set_xlabel("t [s]")
    ax[0].set_title("Fig. 8 - hip trajectories")
    return _save(fig, path)


def plot_stick_and_zmp(plan: GaitPlan, path: str | Path, params: ExoParams | None = None,
                       n_frames: int = 24) -> Path:
    """Fig. 9: stick figure over two periods (x-z) and the ZMP in the support polygons (x-y)."""
    params = ExoParams() if params is None else params
    c = plan.config
    t0 = plan.footsteps[3].t if len(plan.footsteps) > 3 else plan.t[0]
    sel = (plan.t >= t0) & (plan.t <= t0 + 4.0 * c.T_c)
    idx = np.flatnonzero(sel)
    frames = idx[np.linspace(0, len(idx) - 1, n_frames).astype(int)]
    half = np.array([0.0, 0.5 * params.l_1, 0.0])
    k_r, k_l = knee_positions(params, plan.q, plan.ankle_right, plan.hip + half)
    fig, ax = plt.subplots(2, 1, figsize=(8, 7))
    for k in frames:
        for knee, ank, col in ((k_r, plan.ankle_right, "tab:red"),
                               (k_l, plan.ankle_left, "tab:blue")):
            pts = np.array([plan.hip[k], knee[k], ank[k]])
            ax[0].plot(pts[:, 0], pts[:, 2], color=col, lw=0.8, alpha=0.7)
            sole = ank[k, 2] - params.l_fh
            ax[0].plot([ank[k, 0] - params.l_fb, ank[k, 0] + params.l_ff], [sole, sole],
                       color=col, lw=0.8, alpha=0.7)
    ax[0].plot(plan.com[sel, 0], plan.com[sel, 2], "k--", lw=0.8, label="CoM")
    xs = np.linspace(plan.hip[:, 0].min() - 0.3, plan.hip[:, 0].max() + 0.3, 800)
    ax[0].plot(xs, terrain_height(c, xs), color="0.4", lw=1.0)
    ax[0].set_aspect("equal")
    ax[0].set_xlabel("X [m]")
    ax[0].set_ylabel("Z [m]")
    ax[0].set_title("Fig. 9 - stick figure over two periods (red right, blue left)")
    ax[0].legend(loc="upper left", fontsize=8)
    for k in np.unique(plan.polygon_index):
        poly = plan.polygons[k]
        closed = np.vstack([poly, poly[:1]])
        single = len(poly) == 4
        ax[1].plot(closed[:, 0], closed[:, 1], color="tab:green" if single else "0.7",
                   lw=1.0 if single else 0.6)
    ax[1].plot(plan.zmp[:, 0], plan.zmp[:, 1], color="tab:orange", lw=1.0,
               label=f"planned ZMP (min margin {100 * plan.min_zmp_margin:.1f} cm)")
    ax[1].plot(plan.com[:, 0], plan.com[:, 1], "k--", lw=0.7, label="CoM")
    ax[1].set_aspect("equal")
    ax[1].set_xlabel("X [m]")
    ax[1].set_ylabel("Y [m]")
    ax[1].legend(loc="upper left", fontsize=8)
    ax[1].set_title("ZMP in the support polygons (green: single, grey: double support)")
    return _save(fig, path)


def write_figures(plan: GaitPlan, out_dir: str | Path, prefix: str = "",
                  params: ExoParams | None = None) -> list[Path]:
    """Write Fig. 7, 8, 9 PNGs into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    return [plot_ankles(plan, out / f"{prefix}fig7_ankle.png"),
            plot_hip(plan, out / f"{prefix}fig8_hip.png"),
            plot_stick_and_zmp(plan, out / f"{prefix}fig9_stick_zmp.png", params)]


def _save(fig: plt.Figure, path: str | Path) -> Path:
    path = Path(path)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path

"""Walking figures from recorded results (paper Figs. 9 b measured, 10, 11; CoM/ZMP).

Every figure is drawn from a run's structured records (``time`` + ``comp.var`` columns),
not from the controllers' memory. Degrees appear only here, at the plotting edge.

``walk_tracking.png`` (Fig. 10): reference and measured θ1…θ5 and their errors.
``walk_torque.png`` (Fig. 11): torques of joints 1…5.
``walk_zmp.png`` (Fig. 9 b, measured): measured ZMP, planned ZMP and the footprints.
``walk_com.png``: CoM (estimated, true) and ZMP (target, measured) x and y over time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from controller.gait.zmp import foot_rectangle
from orchestrator.exo.figure_files import pyplot, save_figure

__all__ = ["plot_torque_overlay", "plot_tracking_overlay", "walking_figures"]

_JOINTS = (1, 2, 3, 4, 5)


def _has(rec: np.ndarray, *names: str) -> bool:
    fields = rec.dtype.names or ()
    return all(n in fields for n in names)


def plot_tracking_overlay(runs: Mapping[str, np.ndarray], path: Path,
                          joints: Sequence[int] = _JOINTS) -> Path:
    """Fig. 10: reference and measured angle [deg] and error [deg] of ``joints``, one line
    per run (label → records)."""
    plt = pyplot()
    fig, axes = plt.subplots(len(joints), 2, figsize=(10, 1.7 * len(joints) + 0.6),
                             sharex=True, squeeze=False)
    longest = max(runs.values(), key=len)  # the reference over the longest run
    for row, i in zip(axes, joints):
        row[0].plot(longest["time"], np.degrees(longest[f"reference.q_ref[{i}]"]), "k--",
                    lw=1, label="reference")
    for label, rec in runs.items():
        t = rec["time"]
        for row, i in zip(axes, joints):
            q = np.degrees(rec[f"plant.q[{i}]"])
            q_ref = np.degrees(rec[f"reference.q_ref[{i}]"])
            row[0].plot(t, q, lw=0.8, label=label)
            row[1].plot(t, q_ref - q, lw=0.8, label=label)
            row[0].set_ylabel(f"θ{i} [deg]")
            row[1].set_ylabel(f"e{i} [deg]")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    axes[0, 1].legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle("joint tracking (Fig. 10)")
    return save_figure(fig, path, dpi=70)


def plot_torque_overlay(runs: Mapping[str, np.ndarray], path: Path,
                        joints: Sequence[int] = _JOINTS) -> Path:
    """Fig. 11: torques [N·m] of ``joints``, one line per run."""
    plt = pyplot()
    fig, axes = plt.subplots(len(joints), 1, figsize=(8, 1.5 * len(joints) + 0.6),
                             sharex=True, squeeze=False)
    for label, rec in runs.items():
        for ax, i in zip(axes[:, 0], joints):
            ax.plot(rec["time"], rec[f"controller.u[{i}]"], lw=0.7, label=label)
            ax.set_ylabel(f"τ{i} [N·m]")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle("joint torques (Fig. 11)")
    return save_figure(fig, path, dpi=70)


def _plot_zmp(rec: np.ndarray, params: Any, plan: Any, path: Path) -> Path:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(10, 3.2))
    for fs in plan.footsteps:
        r = foot_rectangle((fs.x, fs.y), params.l_ff, params.l_fb, params.foot_width, fs.yaw)
        ax.fill(r[:, 0], r[:, 1], fc="0.9", ec="0.5", lw=0.8)
    ax.plot(plan.zmp[:, 0], plan.zmp[:, 1], "k:", lw=0.8, label="planned ZMP (planner)")
    if _has(rec, "stabilizer.zmp_target[1]"):
        ax.plot(rec["stabilizer.zmp_target[1]"], rec["stabilizer.zmp_target[2]"], lw=0.8,
                label="ZMP target (stabiliser)")
    if _has(rec, "plant.zmp[1]"):
        ax.plot(rec["plant.zmp[1]"], rec["plant.zmp[2]"], lw=0.6, label="measured ZMP/CoP")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_ylim(-0.35, 0.35)
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title("ZMP in the support polygons (Fig. 9 b, measured)")
    return save_figure(fig, path, dpi=70)


def _plot_com(rec: np.ndarray, path: Path) -> Path:
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(9, 4.5), sharex=True)
    t = rec["time"]
    for ax, j, name in zip(axes, (1, 2), ("x", "y")):
        for col, label in ((f"plant.com[{j}]", "CoM (plant, true)"),
                           (f"stabilizer.com_est[{j}]", "CoM (estimated)"),
                           (f"stabilizer.zmp_target[{j}]", "ZMP target"),
                           (f"plant.zmp[{j}]", "ZMP (measured)")):
            if _has(rec, col):
                ax.plot(t, rec[col], lw=0.7, label=label)
        ax.set_ylabel(f"{name} [m]")
    axes[0].legend(loc="upper left", fontsize=7)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("CoM and ZMP")
    return save_figure(fig, path, dpi=70)


def walking_figures(rec: np.ndarray, params: Any, plan: Any, out_dir: Path | str
                    ) -> list[Path]:
    """Write the four walking figures of one run into ``out_dir``; returns their paths."""
    out = Path(out_dir)
    paths: list[Path] = []
    if len(rec) == 0:
        return paths
    if _has(rec, *(f"plant.q[{i}]" for i in _JOINTS),
            *(f"reference.q_ref[{i}]" for i in _JOINTS)):
        paths.append(plot_tracking_overlay({"measured": rec}, out / "walk_tracking.png"))
    if _has(rec, *(f"controller.u[{i}]" for i in _JOINTS)):
        paths.append(plot_torque_overlay({"torque": rec}, out / "walk_torque.png"))
    if params is not None and plan is not None:
        paths.append(_plot_zmp(rec, params, plan, out / "walk_zmp.png"))
    paths.append(_plot_com(rec, out / "walk_com.png"))
    return paths

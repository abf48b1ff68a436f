"""Minimal figures of a scenario run (registered as the ``figures`` extension).

``tracking.png``: reference and measured angle of every joint, and their error;
``torque.png``: joint torques. The walking part adds the paper's figures as its own
extension.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from orchestrator.exo.figure_files import pyplot, save_figure
from orchestrator.exo.scenario.extensions import Extension, PostContext, register_extension

__all__ = ["plot_torques", "plot_tracking"]


def _joints(rec: np.ndarray, prefix: str) -> list[int]:
    names = rec.dtype.names or ()
    out, i = [], 1
    while f"{prefix}[{i}]" in names:
        out.append(i)
        i += 1
    return out


def plot_tracking(ctx: PostContext) -> Path | None:
    """Plot q_ref and q [deg] and the error [deg] per joint; returns the file or None."""
    plt = pyplot()

    rec, pos = ctx.records, ctx.scenario.plant.position
    joints = [i for i in _joints(rec, "reference.q_ref")
              if f"plant.{pos.format(i=i)}" in (rec.dtype.names or ())]
    if not joints:
        return None
    t = rec["time"]
    fig, axes = plt.subplots(len(joints), 2, figsize=(10, 1.6 * len(joints) + 0.6),
                             sharex=True, squeeze=False)
    for row, i in zip(axes, joints):
        q = np.degrees(rec[f"plant.{pos.format(i=i)}"])
        q_ref = np.degrees(rec[f"reference.q_ref[{i}]"])
        row[0].plot(t, q_ref, "k--", lw=1, label="reference")
        row[0].plot(t, q, lw=1, label="measured")
        row[0].set_ylabel(f"θ{i} [deg]")
        row[1].plot(t, q_ref - q, lw=1)
        row[1].set_ylabel(f"e{i} [deg]")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle(f"joint tracking, {ctx.scenario.controller.type}")
    return save_figure(fig, Path(ctx.out_dir) / "tracking.png", dpi=80)


def plot_torques(ctx: PostContext) -> Path | None:
    """Plot the controller's torques u [N·m] per joint; returns the file or None."""
    plt = pyplot()

    rec = ctx.records
    joints = _joints(rec, "controller.u")
    if not joints:
        return None
    fig, ax = plt.subplots(figsize=(10, 4))
    for i in joints:
        ax.plot(rec["time"], rec[f"controller.u[{i}]"], lw=1, label=f"τ{i}")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("torque [N·m]")
    ax.legend(ncol=5, fontsize=7)
    ax.set_title(f"joint torques, {ctx.scenario.controller.type}")
    return save_figure(fig, Path(ctx.out_dir) / "torque.png", dpi=80)


def _postprocess(ctx: PostContext) -> None:
    plot_tracking(ctx)
    plot_torques(ctx)


register_extension(Extension(name="figures", postprocess=_postprocess, section=False))

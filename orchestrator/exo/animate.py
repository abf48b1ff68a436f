"""Stick-figure GIF of a walking run with its ZMP and footprints (paper Fig. 12).

Drawn from the recorded results only: the plant's joint angles, pelvis pose and ankle
positions, through the nominal D-H chain (:mod:`plant_fmu.kinematics`); the measured ZMP
and the planned footprints underneath. Side view (x-z) and top view (x-y).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from controller.gait.zmp import foot_rectangle
from controller.stabilizer.estimator import rpy_matrix
from orchestrator.exo.figure_files import pyplot
from plant_fmu.kinematics import body_frames_from_right_foot

__all__ = ["stick_points", "write_gif"]

# joint centres along the chain: right ankle, knee, hip, left hip, knee, ankle (D-H frames)
_CHAIN_FRAMES = (0, 3, 4, 6, 8, 10)


def stick_points(params: Any, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                 ankle_right: NDArray[np.float64]) -> NDArray[np.float64]:
    """World positions (6, 3) [m] of the right ankle, knee, hip, left hip, knee, ankle.

    The nominal chain with the right foot flat is rotated so that its pelvis has the
    measured attitude and translated so that its right ankle is the measured one.
    """
    T = body_frames_from_right_foot(params, q)
    R = rpy_matrix(*pelvis_rpy) @ T[5, :3, :3].T
    pts = T[list(_CHAIN_FRAMES), :3, 3]
    return ankle_right + pts @ R.T


def write_gif(rec: np.ndarray, params: Any, plan: Any, path: Path | str, *,
              fps: int = 10, max_frames: int = 150) -> Path:
    """Write the animation of ``rec`` to ``path`` (GIF, Pillow writer); returns the path.

    Parameters
    ----------
    rec : structured ndarray
        Recorded results with ``plant.q[i]``, ``plant.pelvis_rpy[j]``,
        ``plant.ankle_right[j]`` and, if present, ``plant.zmp[j]``.
    params : ExoParams
    plan : GaitPlan or None
        Footprints to draw.
    fps : int
        Frames per second of the GIF [1/s]; frames are ``1/fps`` of simulated time apart
        (fewer if the run is longer than ``max_frames / fps``).
    """
    plt = pyplot()
    from matplotlib.animation import FuncAnimation, PillowWriter

    t = np.asarray(rec["time"], dtype=float)
    q = np.column_stack([rec[f"plant.q[{i}]"] for i in range(1, 11)])
    rpy = np.column_stack([rec[f"plant.pelvis_rpy[{i}]"] for i in (1, 2, 3)])
    ank = np.column_stack([rec[f"plant.ankle_right[{i}]"] for i in (1, 2, 3)])
    names = rec.dtype.names or ()
    zmp = (np.column_stack([rec["plant.zmp[1]"], rec["plant.zmp[2]"]])
           if "plant.zmp[1]" in names else None)
    dt = 1.0 / fps
    n = max(1, min(max_frames, int((t[-1] - t[0]) / dt) + 1))
    idx = np.searchsorted(t, t[0] + np.linspace(0.0, t[-1] - t[0], n))
    idx = np.clip(idx, 0, len(t) - 1)
    pts = np.array([stick_points(params, q[k], rpy[k], ank[k]) for k in idx])
    x_lo = float(min(pts[..., 0].min(), 0.0)) - 0.3
    x_hi = float(pts[..., 0].max()) + 0.3
    fig, (ax_s, ax_t) = plt.subplots(2, 1, figsize=(7, 5),
                                     gridspec_kw={"height_ratios": [2, 1]})
    ax_s.set_xlim(x_lo, x_hi)
    ax_s.set_ylim(-0.05, 1.1)
    ax_s.set_aspect("equal")
    ax_s.set_ylabel("z [m]")
    ax_t.set_xlim(x_lo, x_hi)
    ax_t.set_ylim(-0.3, 0.3)
    ax_t.set_aspect("equal")
    ax_t.set_xlabel("x [m]")
    ax_t.set_ylabel("y [m]")
    ax_s.axhline(0.0, color="0.6", lw=0.8)
    if plan is not None:
        for fs in plan.footsteps:
            r = foot_rectangle((fs.x, fs.y), params.l_ff, params.l_fb, params.foot_width)
            ax_t.fill(r[:, 0], r[:, 1], fc="0.92", ec="0.6", lw=0.6)
    (right,) = ax_s.plot([], [], "-o", color="tab:red", lw=2, ms=3)
    (left,) = ax_s.plot([], [], "-o", color="tab:blue", lw=2, ms=3)
    (pelvis,) = ax_s.plot([], [], "-", color="k", lw=2)
    (top,) = ax_t.plot([], [], "-o", color="k", lw=1, ms=2)
    (trace,) = ax_t.plot([], [], "-", color="tab:green", lw=0.8, label="measured ZMP")
    (dot,) = ax_t.plot([], [], "o", color="tab:green", ms=4)
    title = ax_s.set_title("")
    if zmp is not None:
        ax_t.legend(loc="upper right", fontsize=6)

    def draw(j: int) -> tuple[Any, ...]:
        p = pts[j]
        right.set_data(p[0:3, 0], p[0:3, 2])
        left.set_data(p[3:6, 0], p[3:6, 2])
        pelvis.set_data(p[2:4, 0], p[2:4, 2])
        top.set_data(p[:, 0], p[:, 1])
        if zmp is not None:
            k = idx[j]
            trace.set_data(zmp[:k + 1, 0], zmp[:k + 1, 1])
            dot.set_data([zmp[k, 0]], [zmp[k, 1]])
        title.set_text(f"t = {t[idx[j]]:.2f} s")
        return right, left, pelvis, top, trace, dot, title

    anim = FuncAnimation(fig, draw, frames=len(idx), blit=False)
    path = Path(path)
    anim.save(str(path), writer=PillowWriter(fps=fps), dpi=60)
    plt.close(fig)
    return path

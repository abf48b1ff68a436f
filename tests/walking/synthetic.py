"""Synthetic walking recordings for the metric tests: a walk that follows a plan exactly."""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["W", "recording_from_plan"]

W = 800.0
"""Body weight of the synthetic recordings [N]."""


def recording_from_plan(plan: Any, *, offset: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
    """A recording whose feet carry ``W`` exactly when the plan says they stand (0 N in
    swing), ankles at the planned positions (+ ``offset`` in xy [m]) and pelvis on the
    planned hip path, with the real column names of the plant's outputs."""
    t = plan.t
    cols = {"time": t}
    for j, side in enumerate(("right", "left")):
        ank = plan.ankle_right if side == "right" else plan.ankle_left
        stance = plan.stance_flags[:, j]
        cols[f"plant.F_z_{side}"] = np.where(stance, W, 0.0)
        for i in range(3):
            cols[f"plant.ankle_{side}[{i + 1}]"] = ank[:, i] + (offset[i] if i < 2 else 0.0)
    for i in range(3):
        cols[f"plant.pelvis_pos[{i + 1}]"] = plan.hip[:, i]
    for i in range(2):
        cols[f"plant.zmp[{i + 1}]"] = plan.zmp[:, i]
    rec = np.zeros(len(t), dtype=[(k, float) for k in cols])
    for k, v in cols.items():
        rec[k] = v
    return rec

"""Writing a plan: ``plan.csv`` (one row per sample) and ``plan_summary.json``.

CSV columns (SI units, header names carry them):
``t_s``, ``ankle_right_{x,y,z}_m``, ``ankle_left_{x,y,z}_m``, ``hip_{x,y,z}_m``,
``com_{x,y,z}_m``, ``q{i}_rad``, ``dq{i}_rad_s``, ``ddq{i}_rad_s2`` (i = 1..10, Table 1),
``zmp_{x,y}_m``, ``margin_m``, ``foot_pitch_{right,left}_rad`` (toe-down, stairs), ``phase`` (0 double support, 1 right stance, 2 left stance),
``stance_right``, ``stance_left`` (0/1).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from controller.gait.planner import GaitPlan

__all__ = ["csv_columns", "plan_summary", "write_plan_csv", "write_summary"]


def csv_columns() -> list[str]:
    """Column names of ``plan.csv`` in order."""
    cols = ["t_s"]
    for name in ("ankle_right", "ankle_left", "hip", "com"):
        cols += [f"{name}_{a}_m" for a in "xyz"]
    cols += [f"q{i}_rad" for i in range(1, 11)]
    cols += [f"dq{i}_rad_s" for i in range(1, 11)]
    cols += [f"ddq{i}_rad_s2" for i in range(1, 11)]
    cols += ["zmp_x_m", "zmp_y_m", "margin_m", "foot_pitch_right_rad", "foot_pitch_left_rad",
             "phase", "stance_right", "stance_left"]
    return cols


def write_plan_csv(plan: GaitPlan, path: str | Path) -> Path:
    """Write every sample of ``plan`` to ``path`` (CSV with a header row)."""
    path = Path(path)
    data = np.column_stack([plan.t, plan.ankle_right, plan.ankle_left, plan.hip, plan.com,
                            plan.q, plan.dq, plan.ddq, plan.zmp, plan.margin, plan.foot_pitch,
                            plan.phase,
                            plan.stance_flags.astype(int)])
    fmt = ["%.4f"] + ["%.7f"] * (data.shape[1] - 4) + ["%d", "%d", "%d"]
    np.savetxt(path, data, delimiter=",", header=",".join(csv_columns()), comments="",
               fmt=fmt)
    return path


def plan_summary(plan: GaitPlan, extra: dict[str, Any] | None = None) -> dict[str, Any]:
    """Summary numbers of a plan (keys as issue 3 lists, plus the configuration)."""
    c = plan.config
    out: dict[str, Any] = {
        "terrain": c.terrain,
        "n_steps": plan.n_steps,
        "duration_s": float(plan.t[-1]),
        "dt_s": c.dt,
        "n_samples": int(plan.t.shape[0]),
        "zmp_in_support_fraction": plan.zmp_in_support_fraction,
        "min_zmp_margin_m": plan.min_zmp_margin,
        "min_ds_margin_m": plan.min_ds_margin,
        "J": plan.J,
        "J_s": plan.J_s,
        "J_d": plan.J_d,
        "x_sd": c.x_sd, "x_ed": c.x_ed, "y_sd": c.y_sd, "y_ed": c.y_ed,
        "q_min_rad": plan.q.min(axis=0).tolist(),
        "q_max_rad": plan.q.max(axis=0).tolist(),
        "footsteps": [{"side": f.side, "x_m": f.x, "y_m": f.y, "z_m": f.z, "yaw_rad": f.yaw,
                       "t_s": f.t} for f in plan.footsteps],
        "config": {k: getattr(c, k) for k in c.__dataclass_fields__},
    }
    if extra:
        out.update(extra)
    return out


def write_summary(summary: dict[str, Any], path: str | Path) -> Path:
    """Write ``summary`` as indented JSON to ``path``."""
    path = Path(path)
    path.write_text(json.dumps(summary, indent=2) + "\n", encoding="utf-8")
    return path

"""``scenario.json``: what a run was made of, beside its results (for ``exocosim view``).

The scenario's sections as plain data, the start values the plant FMU was given (a replay
rebuilds the plant's model from them) and, for a planned gait, its footprints and its ZMP
sampled every :data:`PLAN_SAMPLE_S`.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["PLAN_SAMPLE_S", "SCENARIO_FILE", "plain", "scenario_record"]

SCENARIO_FILE = "scenario.json"
"""File name of the record in a results directory."""
PLAN_SAMPLE_S = 0.01
"""Sample period of the planned ZMP in the record [s]."""


def plain(x: Any) -> Any:
    """``x`` as JSON-ready data: dataclasses and mappings → dicts, paths → str."""
    if dataclasses.is_dataclass(x) and not isinstance(x, type):
        return {f.name: plain(getattr(x, f.name)) for f in dataclasses.fields(x)}
    if isinstance(x, Mapping):
        return {str(k): plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [plain(v) for v in x]
    if isinstance(x, Path):
        return str(x)
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return x.tolist() if hasattr(x, "tolist") else str(x)


def scenario_record(scenario: Any, plant_start: Mapping[str, Any], plan: Any) -> dict[str, Any]:
    """The ``scenario.json`` content.

    Parameters
    ----------
    scenario : Scenario
    plant_start : mapping
        Start values / parameters given to the plant FMU, by variable name.
    plan : GaitPlan or None

    Returns
    -------
    dict
        ``scenario``, ``plant_start`` and ``plan`` (``None``, or ``footsteps``: list of
        ``{side, x, y, z, yaw, t}`` [m, rad, s], ``t``, ``zmp_x``, ``zmp_y`` [s, m]).
    """
    plan_rec = None
    if plan is not None:
        t = np.asarray(plan.t, dtype=float)
        every = max(1, round(PLAN_SAMPLE_S / float(t[1] - t[0]))) if len(t) > 1 else 1
        plan_rec = {"footsteps": [plain(f) for f in plan.footsteps],
                    "t": t[::every].tolist(), "zmp_x": plan.zmp[::every, 0].tolist(),
                    "zmp_y": plan.zmp[::every, 1].tolist()}
    return {"scenario": plain(scenario), "plant_start": plain(dict(plant_start)),
            "plan": plan_rec}

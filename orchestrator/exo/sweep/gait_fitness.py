"""Fitness of a gait candidate measured in the DART plant (``optimize-gait --in-physics``).

A candidate ``x = (x_sd, x_ed, y_sd, y_ed)`` [m] (the planner's Eq. 12-13 hip offsets) is
written into ``[gait]`` of the scenario document and co-simulated to its end; its fitness
(minimised) is

.. math::

    f = \\begin{cases}
        \\tfrac12\\,\\bar e/(\\bar e + e_0) + \\tfrac12\\,\\exp(-m^+/m_0) & \\text{walked} \\\\
        2 - t_{fall}/t_{end} & \\text{fell} \\\\
        3 & \\text{could not be planned or run}
    \\end{cases}

with ``ē`` the mean over joints of the RMS tracking error [rad], ``e0 = 0.01 rad``,
``m⁺ = max(0, min CoP margin)`` [m] (measured CoP inside the support polygon), ``m0 =
0.01 m``. Any walk beats any fall (f < 1 ≤ f), a longer fall beats a shorter one, and among
walks a smaller error and a larger CoP margin are better.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.exo.scenario import run_scenario, scenario_from_mapping

__all__ = ["E0_RAD", "M0_M", "PhysicsFitness"]

E0_RAD = 0.01
"""Error scale e0 [rad]."""
M0_M = 0.01
"""CoP-margin scale m0 [m]."""


class PhysicsFitness:
    """Picklable ``x [m] -> f [-]``: one co-simulated walk per call (see the module docstring).

    Parameters
    ----------
    document : mapping
        The scenario TOML document (``[gait]`` gets the candidate).
    base_dir : str
        Directory that relative paths of the document are resolved against.
    names : sequence of str
        Gait fields set by ``x``, in order.
    t_end : float
        Duration of a full walk [s] (the reference's end or the stop time; the hip offsets
        do not change it).
    """
    def __init__(self, document: Mapping[str, Any], base_dir: str, names: Sequence[str],
                 t_end: float) -> None:
        self.document = copy.deepcopy(dict(document))
        self.base_dir = base_dir
        self.names = tuple(names)
        self.t_end = float(t_end)

    def details(self, x: Sequence[float]) -> dict[str, Any]:
        """Fitness and the measured quantities it came from, for candidate ``x`` [m]."""
        doc = copy.deepcopy(self.document)
        gait = doc.setdefault("gait", {})
        gait.update({n: float(v) for n, v in zip(self.names, x)})
        out = doc.setdefault("output", {})
        out["figures"] = False
        try:
            s = run_scenario(scenario_from_mapping(doc, base_dir=Path(self.base_dir))).summary
        # an infeasible candidate is a bad fitness, not a crash
        except Exception as exc:  # noqa: BLE001
            return {"fitness": 3.0, "status": "failed", "error": f"{type(exc).__name__}: {exc}"}
        t_end = float(s.get("sim_time_s") or 0.0)
        if s.get("fallen") or s.get("status") != "completed":
            t_fall = s.get("fall_time_s") or t_end
            f = 2.0 - min(1.0, float(t_fall) / self.t_end) if self.t_end > 0 else 2.0
            return {"fitness": f, "status": s.get("status"), "fall_time_s": t_fall}
        errs = [v for v in (s.get("rms_error_rad") or []) if v is not None]
        e = float(np.mean(errs)) if errs else math.inf
        m = s.get("min_cop_margin_m")
        m_pos = max(0.0, float(m)) if m is not None else 0.0
        f = 0.5 * e / (e + E0_RAD) + 0.5 * math.exp(-m_pos / M0_M)
        return {"fitness": f, "status": "completed", "mean_rms_error_rad": e,
                "min_cop_margin_m": m, "steps_completed": s.get("steps_completed")}

    def __call__(self, x: Sequence[float]) -> float:
        """The fitness of ``x`` [-] (what the optimiser minimises)."""
        return float(self.details(x)["fitness"])

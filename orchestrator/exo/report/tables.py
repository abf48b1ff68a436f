"""HTML tables of a report: a run's summary, a comparison of runs (escaped, no script)."""

from __future__ import annotations

import html
import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["comparison_table", "fmt", "scenario_block", "summary_table"]


def fmt(v: Any) -> str:
    """A summary value as short text: floats to 4 significant digits, lists joined."""
    if isinstance(v, bool) or v is None:
        return "–" if v is None else str(v).lower()
    if isinstance(v, float):
        return "–" if not math.isfinite(v) else f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return ", ".join(fmt(x) for x in v)
    if isinstance(v, Mapping):
        return json.dumps(v)
    return str(v)


def summary_table(summary: Mapping[str, Any]) -> str:
    """The ``summary.json`` keys and values as a two-column table."""
    rows = "".join(f"<tr><th>{html.escape(str(k))}</th><td>{html.escape(fmt(v))}</td></tr>"
                   for k, v in summary.items())
    return f'<table class="summary"><tbody>{rows}</tbody></table>'


def _mean_deg(v: Any) -> float | None:
    if not isinstance(v, list) or not v or any(not isinstance(x, (int, float)) for x in v):
        return None
    return math.degrees(sum(v) / len(v))


_COLUMNS: tuple[tuple[str, str], ...] = (
    ("status", "status"), ("walk_success", "walk success"), ("steps_completed", "steps"),
    ("fall_time_s", "fell at [s]"), ("distance_walked_m", "distance [m]"),
    ("zmp_error_rms_m", "ZMP RMS error [m]"),
)


def comparison_table(names: Sequence[str], summaries: Sequence[Mapping[str, Any]],
                     colours: Sequence[str]) -> str:
    """One row per run: status, steps, fall, distance, ZMP error, mean RMS / max joint
    error [deg] and mean RMS torque [N·m]."""
    head = "".join(f"<th>{html.escape(h)}</th>" for _, h in _COLUMNS)
    head = (f"<tr><th>run</th>{head}<th>mean RMS error [deg]</th><th>mean max error [deg]"
            "</th><th>mean RMS torque [N·m]</th></tr>")
    body = []
    for name, s, colour in zip(names, summaries, colours):
        cells = "".join(f"<td>{html.escape(fmt(s.get(k)))}</td>" for k, _ in _COLUMNS)
        tau = s.get("rms_torque_Nm")
        tau_mean = (sum(tau) / len(tau)) if isinstance(tau, list) and tau else None
        body.append(
            f'<tr><th><span class="swatch" style="background:{colour}"></span>'
            f"{html.escape(name)}</th>{cells}"
            f"<td>{fmt(_mean_deg(s.get('rms_error_rad')))}</td>"
            f"<td>{fmt(_mean_deg(s.get('max_error_rad')))}</td><td>{fmt(tau_mean)}</td></tr>")
    return f'<table class="compare"><thead>{head}</thead><tbody>{"".join(body)}</tbody></table>'


def scenario_block(record: Mapping[str, Any], run_toml: str | None = None) -> str:
    """The scenario that produced a run, folded: its ``run.toml`` when there is one, else
    the scenario and plant start values of ``scenario.json``."""
    if run_toml:
        text = run_toml
    elif record.get("scenario") is not None:
        text = json.dumps({"scenario": record["scenario"],
                           "plant_start": record.get("plant_start")}, indent=1)
    else:
        text = "(this run wrote no scenario.json)"
    return f"<details><summary>scenario</summary><pre>{html.escape(text)}</pre></details>"

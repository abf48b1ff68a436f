"""``sweep.csv``: one row per run, the varied values, status, error and flattened metrics.

Columns, in order: ``run_id, index, grid, draw, seed``, the varied dotted paths, ``status``
(``completed`` | ``fallen`` | ``error`` | ``interrupted`` from the run's summary, or
``failed`` = the run raised, ``crashed`` = its worker process died on every try),
``attempts`` (how many times the run was started), ``error`` (first line),
``run_wall_s`` and ``run_cpu_s`` [s] (wall-clock and CPU time of the run in its worker),
then every summary key; lists over joints become ``key[1]`` … ``key[n]``
(1-based, as the joints), nested tables ``key.sub``. Empty cell = null / not applicable.
Rows are in sweep order, whatever order the runs finished in.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from orchestrator.cosim.files import atomic_open

__all__ = [
    "FIXED_COLUMNS",
    "flatten_summary",
    "read_sweep_csv",
    "row_columns",
    "write_sweep_csv",
]

FIXED_COLUMNS: tuple[str, ...] = ("run_id", "index", "grid", "draw", "seed")


def flatten_summary(summary: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten a summary: lists → ``key[i]`` (1-based), tables → ``key.sub``; ``status`` is
    left out (it is the row's own column)."""
    flat: dict[str, Any] = {}
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if not prefix and key == "status":
            continue
        if isinstance(value, Mapping):
            flat.update(flatten_summary(value, prefix=f"{name}."))
        elif isinstance(value, (list, tuple)) and all(
                not isinstance(v, (list, tuple, Mapping)) for v in value):
            for i, v in enumerate(value, start=1):
                flat[f"{name}[{i}]"] = v
        else:
            flat[name] = value
    return flat


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, (list, tuple, Mapping)):
        return json.dumps(value, separators=(",", ":"))
    return str(value)


def row_columns(rows: Sequence[Mapping[str, Any]], varied: Sequence[str]) -> list[str]:
    """All columns of ``rows`` in the documented order (metrics in first-seen order)."""
    cols = list(FIXED_COLUMNS) + list(varied) + ["status", "attempts", "error", "run_wall_s",
                                                 "run_cpu_s"]
    seen = set(cols)
    for row in rows:
        for key in flatten_summary(row.get("summary") or {}):
            if key not in seen:
                seen.add(key)
                cols.append(key)
    return cols


def write_sweep_csv(path: Path, rows: Sequence[Mapping[str, Any]],
                    varied: Sequence[str]) -> None:
    """Write ``rows`` (sorted by ``index``) to ``path`` atomically."""
    rows = sorted(rows, key=lambda r: r["index"])
    cols = row_columns(rows, varied)
    with atomic_open(path, newline="") as fh:
        w = csv.writer(fh)
        w.writerow(cols)
        for row in rows:
            flat = {**{k: row.get(k) for k in FIXED_COLUMNS},
                    **dict(row.get("values") or {}),
                    "status": row.get("status"), "attempts": row.get("attempts"),
                    "error": row.get("error"),
                    "run_wall_s": row.get("run_wall_s"), "run_cpu_s": row.get("run_cpu_s"),
                    **flatten_summary(row.get("summary") or {})}
            w.writerow([_cell(flat.get(c)) for c in cols])


def read_sweep_csv(path: Path) -> list[dict[str, str]]:
    """The rows of a ``sweep.csv`` as dicts of strings (for tools and tests)."""
    with Path(path).open(newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))

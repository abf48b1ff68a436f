"""What one Dask task does: one full co-simulation of one run, its files, its row.

Files under ``DIR/runs/<id>/``: ``run.toml`` (the run's whole scenario: rerun it alone with
``exocosim run --config run.toml``), ``run.json`` (id, index, grid point, draw, seed,
varied values, document), ``row.json`` (its ``sweep.csv`` row) and, written last and
atomically, ``summary.json`` (the run's summary; its presence marks a finished run for
``--resume``). With ``results = "all"`` also ``results.csv`` and the figures.
"""

from __future__ import annotations

import copy
import json
import math
import os
import time
from pathlib import Path
from typing import Any

from .plan import RunTask
from .tomlwrite import dumps_toml

__all__ = ["execute_run", "run_dir_of", "failed_row", "json_safe", "write_json"]


def run_dir_of(out_dir: str | Path, run_id: str) -> Path:
    """``DIR/runs/<id>``."""
    return Path(out_dir) / "runs" / run_id


def json_safe(x: Any) -> Any:
    """``x`` with non-finite floats as ``None`` and tuples as lists (strict JSON)."""
    if hasattr(x, "tolist") and not isinstance(x, (str, bytes)):
        x = x.tolist()  # numpy scalars and arrays
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


def write_json(path: Path, data: Any) -> None:
    """Write ``data`` as indented strict JSON, atomically (temporary file + rename)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(json_safe(data), indent=2, allow_nan=False) + "\n",
                   encoding="utf-8")
    os.replace(tmp, path)


def _meta(task: RunTask) -> dict[str, Any]:
    return {"run_id": task.run_id, "index": task.index, "grid": task.grid_index,
            "draw": task.draw, "seed": task.seed, "values": dict(task.values)}


def failed_row(task: RunTask, status: str, error: str) -> dict[str, Any]:
    """The row of a run that produced no summary (``failed`` or ``crashed``)."""
    return {**_meta(task), "status": status, "error": error.splitlines()[0] if error else "",
            "run_wall_s": None, "summary": {}}


def execute_run(task: RunTask, out_dir: str) -> dict[str, Any]:
    """Run ``task`` to the end (in whichever process calls it) and return its row.

    Never raises for a failing run: an exception while building or running gives a row
    with ``status = "failed"`` and the error's first line. Only the death of the process
    (a crashing FMU) escapes, which Dask reports as ``KilledWorker``.

    Returns
    -------
    dict
        ``run_id, index, grid, draw, seed, values, status, error, run_wall_s`` [s] (the
        whole task: load, build, run, write) and ``summary`` (the run's summary dict).
    """
    from ..scenario import run_scenario, scenario_from_mapping, write_outputs

    t0 = time.perf_counter()
    run_dir = run_dir_of(out_dir, task.run_id)
    run_dir.mkdir(parents=True, exist_ok=True)
    for stale in ("summary.json", "row.json"):
        (run_dir / stale).unlink(missing_ok=True)
    doc = copy.deepcopy(task.document)
    out = doc.setdefault("output", {})
    out["dir"] = str(run_dir.resolve())
    if task.results == "summary":
        out["figures"] = False
    write_json(run_dir / "run.json", {**_meta(task), "document": doc})
    (run_dir / "run.toml").write_text(dumps_toml(doc), encoding="utf-8")
    try:
        scenario = scenario_from_mapping(doc, base_dir=Path(task.base_dir))
        sr = run_scenario(scenario)
        summary = sr.summary
        if task.results == "all":
            write_outputs(sr, run_dir)
            (run_dir / "summary.json").unlink(missing_ok=True)  # rewritten last, below
    except Exception as exc:  # a run that raises is a row, not a lost sweep
        row = failed_row(task, "failed", f"{type(exc).__name__}: {exc}")
        row["run_wall_s"] = time.perf_counter() - t0
        write_json(run_dir / "row.json", row)
        return row
    status = str(summary.get("status", sr.result.status))
    error = ""
    if status not in ("completed", "fallen"):
        err = sr.result.error
        error = f"{type(err).__name__}: {err}" if err is not None else sr.result.reason
    row = {**_meta(task), "status": status, "error": error.splitlines()[0] if error else "",
           "run_wall_s": time.perf_counter() - t0, "summary": summary}
    write_json(run_dir / "row.json", row)
    write_json(run_dir / "summary.json", summary)
    return json_safe(row)

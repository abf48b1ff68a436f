"""What one Dask task does (one full co-simulation of one run, returning its row) and the
files the submitting process keeps per run.

Files under ``DIR/runs/<id>/``: ``run.toml`` (the run's whole scenario: rerun it alone with
``exocosim run --config run.toml``), ``run.json`` (id, index, grid point, draw, seed,
varied values, document), ``row.json`` (its ``sweep.csv`` row) and, written last and
atomically, ``summary.json`` (the run's summary; its presence marks a finished run for
``--resume``), all written by the submitting process, so a remote cluster needs no shared
file system. With ``results = "all"`` the worker also writes ``results.csv`` and the
figures there.
"""

from __future__ import annotations

import copy
import time
from pathlib import Path
from typing import Any

from orchestrator.cosim.errors import FMUProcessError
from orchestrator.cosim.files import json_safe, write_json, write_toml
from orchestrator.exo.scenario import run_scenario, scenario_from_mapping, write_outputs
from orchestrator.exo.sweep.plan import RunTask

__all__ = [
    "FMU_DIED",
    "execute_run",
    "failed_row",
    "prepare_run_dir",
    "run_dir_of",
    "run_document",
    "store_row",
]


FMU_DIED = "_fmu_process_died"
"""Key of a row from :func:`execute_run` (not stored): the run's isolated FMU process died."""


def run_dir_of(out_dir: str | Path, run_id: str) -> Path:
    """``DIR/runs/<id>``."""
    return Path(out_dir) / "runs" / run_id


def _meta(task: RunTask) -> dict[str, Any]:
    return {"run_id": task.run_id, "index": task.index, "grid": task.grid_index,
            "draw": task.draw, "seed": task.seed, "values": dict(task.values)}


def failed_row(task: RunTask, status: str, error: str) -> dict[str, Any]:
    """The row of a run that produced no summary (``failed`` or ``crashed``)."""
    return {**_meta(task), "status": status, "attempts": 1,
            "error": error.splitlines()[0] if error else "", "run_wall_s": None,
            "run_cpu_s": None, "summary": {}}


def run_document(task: RunTask, out_dir: str | Path) -> dict[str, Any]:
    """The scenario document the run executes: ``[output] dir = DIR/runs/<id>`` (absolute),
    figures off unless ``results = "all"``."""
    doc = copy.deepcopy(task.document)
    out = doc.setdefault("output", {})
    out["dir"] = str(run_dir_of(Path(out_dir).resolve(), task.run_id))
    if task.results == "summary":
        out["figures"] = False
    return doc


def prepare_run_dir(task: RunTask, out_dir: str | Path) -> Path:
    """Create ``DIR/runs/<id>``, remove a stale result, write ``run.json`` and ``run.toml``
    (done by the submitting process, before the run is sent to a worker)."""
    run_dir = run_dir_of(out_dir, task.run_id)
    run_dir.mkdir(parents=True, exist_ok=True)
    for stale in ("summary.json", "row.json"):
        (run_dir / stale).unlink(missing_ok=True)
    doc = run_document(task, out_dir)
    write_json(run_dir / "run.json", {**_meta(task), "document": doc})
    write_toml(run_dir / "run.toml", doc)
    return run_dir


def store_row(row: dict[str, Any], out_dir: str | Path) -> None:
    """Write ``row.json`` and then, for a run with a summary, ``summary.json`` (last: its
    presence marks the run as finished for ``--resume``)."""
    row.pop(FMU_DIED, None)
    run_dir = run_dir_of(out_dir, row["run_id"])
    run_dir.mkdir(parents=True, exist_ok=True)
    write_json(run_dir / "row.json", row)
    if row.get("summary"):
        write_json(run_dir / "summary.json", row["summary"])


def execute_run(task: RunTask, out_dir: str) -> dict[str, Any]:
    """Run ``task`` to the end (in whichever process calls it) and return its row.

    Never raises for a failing run: an exception while building or running gives a row
    with ``status = "failed"`` and the error's first line. An isolated FMU (``[plant]
    isolate``, the default for FMUs other than ExoPlant) that crashes or hangs costs only
    its run: ``status = "error"`` with the summary so far. Only the death of this process
    (an in-process FMU crashing) escapes, which Dask reports as ``KilledWorker``. Writes nothing
    itself except, with ``results = "all"``, ``results.csv`` and figures into
    ``DIR/runs/<id>`` (which must then be on a file system the workers share).

    Returns
    -------
    dict
        ``run_id, index, grid, draw, seed, values, status, error``, ``run_wall_s`` and
        ``run_cpu_s`` [s] (wall-clock and CPU time of the whole task: load, build, run; their
        ratio shows how much of a core the run got) and ``summary`` (the run's summary, strict JSON).
    """
    t0 = time.perf_counter()
    c0 = time.process_time()
    doc = run_document(task, out_dir)
    try:
        scenario = scenario_from_mapping(doc, base_dir=Path(task.base_dir))
        sr = run_scenario(scenario)
        summary = sr.summary
        if task.results == "all":
            write_outputs(sr, run_dir_of(out_dir, task.run_id))
    # a run that raises is a row, not a lost sweep
    except Exception as exc:  # noqa: BLE001
        row = failed_row(task, "failed", f"{type(exc).__name__}: {exc}")
        row["run_wall_s"] = time.perf_counter() - t0
        row["run_cpu_s"] = time.process_time() - c0
        return row
    status = str(summary.get("status", sr.result.status))
    error = ""
    err = sr.result.error
    if status not in ("completed", "fallen"):
        error = f"{type(err).__name__}: {err}" if err is not None else sr.result.reason
    row = {**_meta(task), "status": status, "attempts": 1,
           "error": error.splitlines()[0] if error else "",
           "run_wall_s": time.perf_counter() - t0, "run_cpu_s": time.process_time() - c0,
           "summary": summary}
    row = json_safe(row)
    # an isolated FMU whose process died: the submitting process may retry the run
    row[FMU_DIED] = isinstance(err, FMUProcessError) and err.process_died
    return row

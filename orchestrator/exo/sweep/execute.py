"""Run a planned sweep on a Dask client: submit, collect, retry, record, resume.

At most as many runs are in flight as the cluster has worker threads (each worker holds one
run), so a worker that dies takes only its own run with it; the next run is submitted as
soon as one finishes. Dask's scheduler places the runs; this module bounds the submission
window, retries runs whose worker died and records results.

Worker loss: a run whose worker process died (``KilledWorker``: the OOM killer, a lost
node, an in-process FMU that crashed) is submitted again, up to ``retries`` times, with its
plant FMU isolated in a child process (``[plant] isolate = true``, the same numbers), so
that an FMU which crashes on every try costs its own child process and never another
worker. A retry whose isolated FMU process dies again counts as another crash; after the
last try the run is ``crashed``. A run that fails inside Python (``failed``, or a run
status such as ``error``) is deterministic and not retried. ``attempts`` counts the tries.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import uuid
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.cosim.sweep.cluster import DEFAULT_RETRIES, total_threads, worker_died
from orchestrator.cosim.sweep.table import write_sweep_csv
from orchestrator.exo.sweep.plan import RunTask
from orchestrator.exo.sweep.worker import (
    FMU_DIED,
    execute_run,
    failed_row,
    prepare_run_dir,
    run_dir_of,
    store_row,
)

__all__ = ["RETRYABLE_STATUSES", "SweepOutcome", "finished_row", "isolated",
           "run_sweep"]

RETRYABLE_STATUSES = ("crashed", "failed", "error")
"""Statuses of runs without results that ``--resume --retry-failed`` runs again (plain
``--resume`` keeps them)."""


@dataclass(kw_only=True)
class SweepOutcome:
    """What a sweep produced.

    Attributes
    ----------
    rows : list of dict
        One row per run, in sweep order (see :func:`~.worker.execute_run`).
    ran, skipped : list of str
        Run ids executed now / taken from ``DIR`` by ``--resume``.
    csv_path : pathlib.Path
        ``DIR/sweep.csv``.
    """

    rows: list[dict[str, Any]] = field(default_factory=list)
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    csv_path: Path = Path("sweep.csv")

    def count(self, status: str) -> int:
        """Number of rows with this status."""
        return sum(1 for r in self.rows if r["status"] == status)


def _canonical(x: Any) -> str:
    return json.dumps(x, sort_keys=True, separators=(",", ":"))


def finished_row(task: RunTask, out_dir: Path, *, retry_failed: bool = False
                 ) -> dict[str, Any] | None:
    """The stored row of ``task`` if ``runs/<id>/`` holds a run of the same varied values
    and scenario document that finished (``summary.json``) or ended ``crashed``/``failed``
    (``row.json``), else ``None``; with ``retry_failed``, also ``None`` for a run whose
    status is in :data:`RETRYABLE_STATUSES`."""
    d = run_dir_of(out_dir, task.run_id)
    try:
        meta = json.loads((d / "run.json").read_text(encoding="utf-8"))
        row = json.loads((d / "row.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    status = row.get("status")
    if retry_failed and status in RETRYABLE_STATUSES:
        return None
    if not (d / "summary.json").is_file() and status not in RETRYABLE_STATUSES:
        return None
    doc = dict(meta.get("document", {}))
    doc.pop("output", None)
    mine = {k: v for k, v in task.document.items() if k != "output"}
    if _canonical(meta.get("values")) != _canonical(dict(task.values)) or \
            _canonical(doc) != _canonical(json.loads(json.dumps(mine))):
        return None
    row.setdefault("attempts", 1)  # a row stored before retries existed
    row["index"] = task.index  # the position in *this* sweep
    row["grid"], row["draw"] = task.grid_index, task.draw
    return row


def isolated(task: RunTask) -> RunTask:
    """``task`` with its plant FMU in a child process (``[plant] isolate = true``)."""
    doc = copy.deepcopy(task.document)
    doc.setdefault("plant", {})["isolate"] = True
    return dataclasses.replace(task, document=doc)


def _error_line(exc: BaseException) -> str:
    if worker_died(exc):
        return "worker process died during the run (KilledWorker)"
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def run_sweep(client: Any, tasks: Sequence[RunTask], out_dir: Path, varied: Sequence[str], *,
              resume: bool = False, retry_failed: bool = False,
              retries: int = DEFAULT_RETRIES,
              on_row: Callable[[dict[str, Any], bool], None] | None = None) -> SweepOutcome:
    """Run ``tasks`` on ``client`` and write ``DIR/sweep.csv`` (rewritten after every run).

    Parameters
    ----------
    client : distributed.Client
    tasks : sequence of RunTask
        From :func:`~.plan.plan_runs`, already validated.
    out_dir : pathlib.Path
        Results directory ``DIR``.
    varied : sequence of str
        Varied dotted paths (the CSV's value columns; paths of the tasks' values missing
        here, like the automatic ``disturbance.seed`` of draws, are appended).
    resume : bool
        Skip runs whose results are already in ``DIR`` (:func:`finished_row`), also those
        that ended ``crashed`` or ``failed``.
    retry_failed : bool
        With ``resume``: run again the stored runs whose status is in
        :data:`RETRYABLE_STATUSES`.
    retries : int
        Tries after the first for a run whose worker died (module docstring) (>= 0).
    on_row : callable, optional
        ``on_row(row, skipped)`` after each run (a progress bar).

    Returns
    -------
    SweepOutcome
    """
    from distributed import as_completed

    if int(retries) < 0:
        raise ValueError(f"retries must be >= 0, got {retries}")
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    outcome = SweepOutcome(csv_path=out_dir / "sweep.csv")
    rows: dict[int, dict[str, Any]] = {}
    pending: deque[RunTask] = deque()
    for task in tasks:
        row = finished_row(task, out_dir, retry_failed=retry_failed) if resume else None
        if row is None:
            pending.append(task)
        else:
            rows[task.index] = row
            outcome.skipped.append(task.run_id)
            if on_row is not None:
                on_row(row, True)
    all_varied = list(dict.fromkeys([*varied, *(p for t in tasks for p, _ in t.values)]))

    def flush() -> None:
        write_sweep_csv(outcome.csv_path, list(rows.values()), all_varied)

    flush()
    for task in pending:  # run.json / run.toml of every run before the first starts
        prepare_run_dir(task, out_dir)
    tag = uuid.uuid4().hex[:8]
    out_abs = str(out_dir.resolve())
    inflight: dict[str, tuple[RunTask, int]] = {}  # key -> (task, its try 1, 2, ...)
    tries: dict[int, int] = {}  # run index -> tries submitted so far
    queue = as_completed()

    def submit() -> None:
        slots = total_threads(client)
        # one run in flight at least: while a dead worker restarts the cluster may count none
        while pending and (len(inflight) < slots or not inflight):
            task = pending.popleft()
            n = tries[task.index] = tries.get(task.index, 0) + 1
            fut = client.submit(execute_run, task if n == 1 else isolated(task), out_abs,
                                pure=False, key=f"exocosim-run-{task.run_id}-{tag}-{n}",
                                retries=0)
            inflight[fut.key] = (task, n)
            queue.add(fut)

    submit()
    for fut in queue:
        task, n = inflight.pop(fut.key)
        died = False
        try:
            row = fut.result()
            died = n > 1 and bool(row.get(FMU_DIED))  # the isolated retry's FMU died again
        # KilledWorker (crash) or a transport error
        except Exception as exc:  # noqa: BLE001
            died = worker_died(exc)
            row = failed_row(task, "crashed" if died else "failed", _error_line(exc))
        fut.release()
        if died and n <= retries:
            pending.appendleft(task)  # again, first in line, with its FMU isolated
            submit()
            continue
        if died:
            row["status"] = "crashed"
        row["attempts"] = n
        submit()  # keep the worker busy first, then record
        store_row(row, out_dir)
        rows[task.index] = row
        outcome.ran.append(task.run_id)
        flush()
        if on_row is not None:
            on_row(row, False)
    outcome.rows = [rows[i] for i in sorted(rows)]
    return outcome

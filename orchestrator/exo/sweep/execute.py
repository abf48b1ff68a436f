"""Run a planned sweep on a Dask client: submit, collect, record, resume.

At most as many runs are in flight as the cluster has worker threads (each worker holds one
run), so a worker that dies takes only its own run with it; the next run is submitted as
soon as one finishes. Dask's scheduler places the runs; this module only bounds the
submission window and records results.
"""

from __future__ import annotations

import json
import uuid
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.cosim.sweep.cluster import total_threads
from orchestrator.cosim.sweep.table import write_sweep_csv
from orchestrator.exo.sweep.plan import RunTask
from orchestrator.exo.sweep.worker import (
    execute_run,
    failed_row,
    prepare_run_dir,
    run_dir_of,
    store_row,
)

__all__ = ["SweepOutcome", "finished_row", "run_sweep"]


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


def finished_row(task: RunTask, out_dir: Path) -> dict[str, Any] | None:
    """The stored row of ``task`` if ``runs/<id>/summary.json`` exists and the stored run has
    the same varied values and scenario document; else ``None``."""
    d = run_dir_of(out_dir, task.run_id)
    try:
        if not (d / "summary.json").is_file():
            return None
        meta = json.loads((d / "run.json").read_text(encoding="utf-8"))
        row = json.loads((d / "row.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    doc = dict(meta.get("document", {}))
    doc.pop("output", None)
    mine = {k: v for k, v in task.document.items() if k != "output"}
    if _canonical(meta.get("values")) != _canonical(dict(task.values)) or \
            _canonical(doc) != _canonical(json.loads(json.dumps(mine))):
        return None
    row["index"] = task.index  # the position in *this* sweep
    row["grid"], row["draw"] = task.grid_index, task.draw
    return row


def _error_line(exc: BaseException) -> str:
    from distributed import KilledWorker
    if isinstance(exc, KilledWorker):
        return "worker process died during the run (KilledWorker)"
    text = str(exc).splitlines()[0] if str(exc) else ""
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def run_sweep(client: Any, tasks: Sequence[RunTask], out_dir: Path, varied: Sequence[str], *,
              resume: bool = False,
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
        Skip runs whose results are already in ``DIR`` (:func:`finished_row`).
    on_row : callable, optional
        ``on_row(row, skipped)`` after each run (a progress bar).

    Returns
    -------
    SweepOutcome
    """
    from distributed import as_completed

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    outcome = SweepOutcome(csv_path=out_dir / "sweep.csv")
    rows: dict[int, dict[str, Any]] = {}
    pending: deque[RunTask] = deque()
    for task in tasks:
        row = finished_row(task, out_dir) if resume else None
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
    inflight: dict[str, RunTask] = {}
    queue = as_completed()

    def submit() -> None:
        slots = total_threads(client)
        while pending and len(inflight) < slots:
            task = pending.popleft()
            fut = client.submit(execute_run, task, out_abs, pure=False,
                                key=f"exocosim-run-{task.run_id}-{tag}", retries=0)
            inflight[fut.key] = task
            queue.add(fut)

    submit()
    for fut in queue:
        task = inflight.pop(fut.key)
        try:
            row = fut.result()
        # KilledWorker (crash) or a transport error
        except Exception as exc:  # noqa: BLE001
            status = "crashed" if "KilledWorker" in type(exc).__name__ else "failed"
            row = failed_row(task, status, _error_line(exc))
        fut.release()
        submit()  # keep the worker busy first, then record
        store_row(row, out_dir)
        rows[task.index] = row
        outcome.ran.append(task.run_id)
        flush()
        if on_row is not None:
            on_row(row, False)
    outcome.rows = [rows[i] for i in sorted(rows)]
    return outcome

"""Helpers shared by the commands: the Dask cluster and output options, command-line
overrides of a scenario document, the progress bar of a set of runs, writing (partial)
results, re-raising failures."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterable
from contextlib import AbstractContextManager
from pathlib import Path
from typing import TYPE_CHECKING, Any

from orchestrator.cosim.sweep.cluster import DEFAULT_RETRIES

if TYPE_CHECKING:
    from orchestrator.cosim.master import RunResult

__all__ = ["add_cluster_options", "add_out_option", "add_retry_failed_option", "check_counts",
           "check_retries", "cluster_client",
           "put_overrides", "raise_for_result", "runs_progress", "write_run_outputs"]


def add_cluster_options(p: argparse.ArgumentParser, prefix: str = "") -> None:
    """``--workers``, ``--scheduler`` and ``--connect-timeout``: where a command's walks run
    (a local Dask cluster or an existing scheduler); ``prefix`` starts each help text."""
    p.add_argument("--workers", type=int, default=None, metavar="N",
                   help=f"{prefix}worker processes of the local cluster (default: the core "
                        "count)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help=f"{prefix}existing Dask scheduler, e.g. tcp://host:8786 (no local "
                        "cluster)")
    p.add_argument("--connect-timeout", type=float, default=5.0, metavar="S",
                   help=f"{prefix}seconds to wait for --scheduler (default 5)")
    p.add_argument("--retries", type=int, default=DEFAULT_RETRIES, metavar="N",
                   help=f"{prefix}tries after the first for a walk whose worker process died, "
                        f"with its FMU isolated (default {DEFAULT_RETRIES}; 0: none)")


def add_retry_failed_option(p: argparse.ArgumentParser, prefix: str = "") -> None:
    """``--retry-failed``: with ``--resume``, run again what ended crashed/failed/error."""
    p.add_argument("--retry-failed", action="store_true",
                   help=f"{prefix}with --resume: run again the walks stored as crashed, "
                        "failed or error (plain --resume keeps them)")


def check_retries(args: argparse.Namespace) -> None:
    """Raise ``ValueError`` for ``--retries`` below 0 or ``--retry-failed`` without
    ``--resume``."""
    if args.retries < 0:
        raise ValueError(f"--retries must be >= 0, got {args.retries}")
    if getattr(args, "retry_failed", False) and not getattr(args, "resume", False):
        raise ValueError("--retry-failed needs --resume")


def cluster_client(args: argparse.Namespace) -> AbstractContextManager[Any]:
    """The Dask client of the options of :func:`add_cluster_options` (a context manager)."""
    from orchestrator.exo.sweep import dask_client
    return dask_client(workers=args.workers, scheduler=args.scheduler,
                       connect_timeout=args.connect_timeout)


def check_counts(args: argparse.Namespace, *names: str) -> None:
    """Raise ``ValueError`` for the first of the options ``names`` given a value below 1."""
    for name in names:
        v = getattr(args, name)
        if v is not None and v < 1:
            raise ValueError(f"--{name} must be >= 1, got {v}")


def add_out_option(p: argparse.ArgumentParser, default: str,
                   what: str = "output directory") -> None:
    """``--out DIR``, by default ``./default``; ``what`` starts the help text."""
    p.add_argument("--out", type=Path, default=Path(default), metavar="DIR",
                   help=f"{what} (default ./{default})")


def put_overrides(document: dict[str, dict[str, Any]],
                  items: Iterable[tuple[str, str, Any]]) -> dict[str, dict[str, Any]]:
    """Set ``document[section][key] = value`` for each ``(section, key, value)`` whose value
    is not None (options left out keep the file's value); returns ``document``."""
    for section, key, value in items:
        if value is not None:
            document.setdefault(section, {})[key] = value
    return document


def runs_progress(total: int, desc: str, unit: str,
                  postfix: Callable[[dict[str, Any], bool], str], initial: int = 0
                  ) -> tuple[Any, Any]:
    """A tqdm bar on stderr over ``total`` runs of ``run_sweep`` and its ``on_row`` callback
    (``postfix(row, skipped)`` names the run just done); ``(None, None)`` when stderr is not
    a terminal."""
    if not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm
    bar = tqdm(total=total, initial=initial, unit=unit, desc=desc, file=sys.stderr)

    def update(row: dict[str, Any], skipped: bool) -> None:
        bar.update(1)
        bar.set_postfix_str(postfix(row, skipped))
    return bar, update


def write_run_outputs(out: Path, result: RunResult, summary: dict[str, Any]) -> None:
    """Write ``results.csv`` and ``summary.json`` into ``out`` (created if missing)."""
    from orchestrator.cosim.files import write_json
    from orchestrator.cosim.recording import write_csv

    out.mkdir(parents=True, exist_ok=True)
    write_csv(out / "results.csv", result.records)
    write_json(out / "summary.json", summary)


def raise_for_result(result: RunResult) -> None:
    """Re-raise what ended a failed run (after its outputs were written)."""
    if result.status == "interrupted":
        raise KeyboardInterrupt
    if result.error is not None:
        raise result.error
    if result.status == "discarded":
        raise RuntimeError(result.reason)

"""Helpers shared by the commands: the Dask cluster options, the progress bar of a set of
runs, writing (partial) results, re-raising failures."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from orchestrator.cosim.files import write_json
from orchestrator.cosim.master import RunResult
from orchestrator.cosim.recording import write_csv

__all__ = ["add_cluster_options", "raise_for_result", "runs_progress", "write_run_outputs"]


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

"""Helpers shared by the run-type commands: writing (partial) results, re-raising failures."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from orchestrator.cosim.files import write_json
from orchestrator.cosim.master import RunResult
from orchestrator.cosim.recording import write_csv

__all__ = ["raise_for_result", "write_run_outputs"]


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

"""Which kind of results directory a path is: a run's, a comparison's or a sweep's."""

from __future__ import annotations

from pathlib import Path

from orchestrator.cosim.recording import RESULT_FORMATS
from orchestrator.exo.report.errors import ReportError

__all__ = ["REPORT_FILE", "has_results", "kind_of"]

REPORT_FILE = "report.html"
"""File name of the report in the directory it describes."""


def has_results(directory: Path) -> bool:
    """Whether ``directory`` holds a run's recorded results and its ``summary.json``."""
    return (directory / "summary.json").is_file() and any(
        (directory / f"results.{fmt}").is_file() for fmt in RESULT_FORMATS)


def kind_of(directory: str | Path) -> str:
    """``"run"``, ``"compare"`` or ``"sweep"``: what wrote ``directory``.

    Raises
    ------
    ReportError
        The path is missing, not a directory, or none of the three.
    """
    d = Path(directory)
    if not d.exists():
        raise ReportError(str(d), "no such directory")
    if not d.is_dir():
        raise ReportError(str(d), "is not a directory")
    if (d / "comparison.json").is_file():
        return "compare"
    if (d / "sweep.csv").is_file():
        return "sweep"
    if has_results(d):
        return "run"
    raise ReportError(str(d), "is not a results directory of exocosim run, compare or sweep "
                              "(no results.csv + summary.json, comparison.json or sweep.csv)")

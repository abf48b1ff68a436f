"""Write the report of a run, a comparison or a sweep into its directory."""

from __future__ import annotations

import html
import json
from pathlib import Path

from orchestrator.cosim.files import write_text
from orchestrator.exo.report.errors import ReportError
from orchestrator.exo.report.layout import REPORT_FILE, has_results, kind_of
from orchestrator.exo.report.page import COLOURS
from orchestrator.exo.report.run_pages import run_page, subtitle, walkers_page
from orchestrator.exo.report.sweep_page import sweep_page
from orchestrator.exo.report.tables import comparison_table, scenario_block
from orchestrator.exo.report.walker import load_walker

__all__ = ["write_report"]


def _compare_page(directory: Path) -> str:
    try:
        names = list(json.loads((directory / "comparison.json").read_text()))
    except (OSError, ValueError) as exc:
        raise ReportError(str(directory / "comparison.json"), f"unreadable ({exc})") from None
    runs = [n for n in names if has_results(directory / n)]
    if not runs:
        raise ReportError(str(directory), "none of the comparison's runs kept its results")
    walkers = [load_walker(directory / n, n) for n in runs]
    md = directory / "comparison.md"
    tables = ["<h2>comparison</h2>",
              comparison_table(runs, [w.summary for w in walkers], COLOURS),
              "<details><summary>comparison.md</summary>"
              f"<pre>{html.escape(md.read_text())}</pre></details>"
              if md.is_file() else "",
              scenario_block(walkers[-1].record)]
    return walkers_page(walkers, title=f"exocosim compare: {directory.resolve().name}",
                        subtitle=" vs ".join(runs) + " · " + subtitle(walkers[-1].summary),
                        tables=tables)


def write_report(directory: str | Path) -> Path:
    """Write ``directory/report.html`` for the results of ``run``, ``compare`` or ``sweep``.

    Returns
    -------
    pathlib.Path
        The report file.

    Raises
    ------
    ReportError
        The directory is missing, not results of those commands, or its files unreadable.
    """
    d = Path(directory)
    kind = kind_of(d)
    if kind == "run":
        text = run_page(d)
    elif kind == "compare":
        text = _compare_page(d)
    else:
        text = sweep_page(d)
    return write_text(d / REPORT_FILE, text)

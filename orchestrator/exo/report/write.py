"""Write the report of a run, a comparison or a sweep into its directory."""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from orchestrator.cosim.files import write_text
from orchestrator.exo.report.errors import ReportError
from orchestrator.exo.report.layout import REPORT_FILE, has_results, kind_of
from orchestrator.exo.report.page import COLOURS, page
from orchestrator.exo.report.tables import comparison_table, scenario_block, summary_table
from orchestrator.exo.report.walker import Walker, load_walker

__all__ = ["run_page", "walkers_page", "write_report"]


def walkers_page(walkers: Sequence[Walker], *, title: str, subtitle: str,
                 tables: Sequence[str]) -> str:
    """The page of one run or of runs overlaid (ghosted colours when more than one)."""
    data = {"walkers": [w.data for w in walkers], "ghost": len(walkers) > 1,
            "colours": list(COLOURS[:len(walkers)])}
    return page(title=title, subtitle=subtitle, data=data, tables=tables)


def _subtitle(s: dict) -> str:
    return (f"{s.get('controller', '?')} · {s.get('terrain', '?')} · {s.get('base', '?')} "
            f"base · {s.get('status', '?')} · {s.get('sim_time_s', 0.0):.3f} s simulated")


def run_page(directory: Path) -> str:
    """The page of a run's results directory."""
    w = load_walker(directory)
    toml = directory / "run.toml"
    return walkers_page(
        [w], title=f"exocosim run: {directory.resolve().name}", subtitle=_subtitle(w.summary),
        tables=["<h2>summary</h2>", summary_table(w.summary),
                scenario_block(w.record, toml.read_text() if toml.is_file() else None)])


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
              f"<details><summary>comparison.md</summary><pre>{_escape(md)}</pre></details>"
              if md.is_file() else "",
              scenario_block(walkers[-1].record)]
    return walkers_page(walkers, title=f"exocosim compare: {directory.resolve().name}",
                        subtitle=" vs ".join(runs) + " · " + _subtitle(walkers[-1].summary),
                        tables=tables)


def _escape(path: Path) -> str:
    import html
    return html.escape(path.read_text())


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
        from orchestrator.exo.report.sweep_page import sweep_page
        text = sweep_page(d)
    return write_text(d / REPORT_FILE, text)

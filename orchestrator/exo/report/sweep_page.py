"""A sweep's page: the per-run table (sortable, filterable, linking to each kept run's own
report) and the sweep's figures, inlined."""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path

from orchestrator.cosim.files import write_text
from orchestrator.cosim.sweep.table import FIXED_COLUMNS, read_sweep_csv
from orchestrator.exo.report.errors import ReportError
from orchestrator.exo.report.layout import REPORT_FILE, has_results
from orchestrator.exo.report.page import page
from orchestrator.exo.report.run_pages import run_page
from orchestrator.exo.sweep.worker import run_dir_of

__all__ = ["FIGURES", "sweep_page"]

FIGURES = ("sweep_plot.png", "sweep_cases.png")
"""The sweep's figures shown when present."""
_METRICS = ("status", "walk_success", "steps_completed", "fallen", "fall_time_s")


def _mean_rms_deg(row: dict[str, str]) -> str:
    vals = [float(v) for k, v in row.items() if k.startswith("rms_error_rad[") and v]
    return f"{math.degrees(sum(vals) / len(vals)):.4g}" if vals else ""


def _figure(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return (f'<figure><img alt="{html.escape(path.name)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(path.name)}</figcaption></figure>")


def _stale(run_dir: Path) -> bool:
    """Whether ``run_dir/report.html`` is missing or older than the run's files."""
    report = run_dir / REPORT_FILE
    if not report.is_file():
        return True
    newest = max(p.stat().st_mtime for p in run_dir.iterdir() if p.name != REPORT_FILE)
    return report.stat().st_mtime < newest


def sweep_page(directory: Path) -> str:
    """The page of a sweep's directory; writes the report of every run whose results were
    kept (``runs/<id>/report.html``, unless one newer than the run's files is there) and
    links to it.

    Raises
    ------
    ReportError
        An unreadable ``sweep.csv``, or one without a ``run_id`` column.
    """
    try:
        rows = read_sweep_csv(directory / "sweep.csv")
    except (OSError, ValueError) as exc:
        raise ReportError(str(directory / "sweep.csv"), f"unreadable ({exc})") from None
    cols = list(rows[0]) if rows else []
    if rows and "run_id" not in cols:
        raise ReportError(str(directory / "sweep.csv"), "has no run_id column")
    varied = cols[len(FIXED_COLUMNS):cols.index("status")] if "status" in cols else []
    shown = ["run_id", *varied, *_METRICS]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in shown)
    body = []
    for row in rows:
        run_dir = run_dir_of(directory, row["run_id"])
        link = html.escape(row["run_id"])
        if has_results(run_dir):
            if _stale(run_dir):
                write_text(run_dir / REPORT_FILE, run_page(run_dir))
            link = (f'<a href="runs/{html.escape(row["run_id"])}/{REPORT_FILE}">'
                    f"{link}</a>")
        cells = [f"<td>{link}</td>"] + [f"<td>{html.escape(row.get(c, ''))}</td>"
                                        for c in shown[1:]]
        err = html.escape(row.get("error", ""))
        body.append(f'<tr title="{err}">{"".join(cells)}<td>{_mean_rms_deg(row)}</td></tr>')
    table = (f'<input id="filter" type="search" placeholder="filter rows (text in any cell)">'
             f'<table id="runs"><thead><tr>{head}<th>mean RMS error [deg]</th></tr></thead>'
             f'<tbody>{"".join(body)}</tbody></table>')
    figures = [_figure(directory / f) for f in FIGURES if (directory / f).is_file()]
    ok = sum(1 for r in rows if r.get("status") in ("completed", "fallen"))
    return page(title=f"exocosim sweep: {directory.resolve().name}",
                subtitle=f"{len(rows)} runs, {ok} with results; click a column to sort",
                data=None, tables=[table, *figures], script="sweep.js")

"""``report.html``: one self-contained, offline page per results directory.

A run's page replays the walk in 3D (the plant's own shapes, :mod:`plant_fmu.replay`) with a
timeline and linked plots; a comparison's overlays its runs; a sweep's is a sortable,
filterable table of its runs (:mod:`.sweep_page`). :func:`write_report` picks the page from
what the directory holds (:func:`.layout.kind_of`).
"""

from __future__ import annotations

from orchestrator.exo.report.errors import ReportError
from orchestrator.exo.report.layout import REPORT_FILE, kind_of
from orchestrator.exo.report.write import write_report

__all__ = ["REPORT_FILE", "ReportError", "kind_of", "write_report"]

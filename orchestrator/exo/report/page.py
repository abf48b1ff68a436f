"""The self-contained HTML page: inlined plotly.js, the page's own script and style, the
report data as JSON; no network reference anywhere.

Plotly (the ``plotly`` package's offline bundle) draws both the 3D scene (``mesh3d`` boxes
posed by the page script per frame) and the linked 2D plots.
"""

from __future__ import annotations

import html
import json
from collections.abc import Sequence
from importlib import resources
from typing import Any

__all__ = ["COLOURS", "asset", "page", "plotly_js"]

COLOURS: tuple[str, ...] = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")
"""Colour of the n-th run of a report."""


def asset(name: str) -> str:
    """Text of a file of :mod:`orchestrator.exo.report.assets`."""
    return (resources.files("orchestrator.exo.report") / "assets" / name).read_text("utf-8")


def plotly_js() -> str:
    """The plotly.js bundle of the installed ``plotly`` package (no CDN)."""
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _json_script(data: Any) -> str:
    text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    return text.replace("</", "<\\/")  # no "</script>" inside the script element


def page(*, title: str, subtitle: str, data: dict[str, Any] | None,
         tables: Sequence[str], script: str = "report.js") -> str:
    """The whole HTML document.

    Parameters
    ----------
    title, subtitle : str
        Plain text of the heading.
    data : dict or None
        The page script's data (``{"walkers": [...], "ghost": bool}``); ``None``: no scene
        and no plots (a sweep's page).
    tables : sequence of str
        HTML blocks shown below the plots (already escaped).
    script : str
        The page script among the assets.
    """
    viewer = "" if data is None else asset("viewer.html")
    payload = "" if data is None else (
        f'<script type="application/json" id="report-data">{_json_script(data)}</script>')
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        f"<title>{html.escape(title)}</title><style>{asset('report.css')}</style>"
        + ("" if data is None else f"<script>{plotly_js()}</script>")
        + f"</head><body><header><h1>{html.escape(title)}</h1>"
        f"<p class=\"sub\">{html.escape(subtitle)}</p></header>{viewer}"
        f"<section id=\"tables\">{''.join(tables)}</section>{payload}"
        f"<script>{asset(script)}</script></body></html>\n")

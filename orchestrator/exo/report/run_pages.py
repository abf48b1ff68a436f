"""The page of one run, or of runs overlaid (a comparison)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from orchestrator.exo.report.page import COLOURS, page
from orchestrator.exo.report.tables import scenario_block, summary_table
from orchestrator.exo.report.walker import Walker, load_walker

__all__ = ["run_page", "subtitle", "walkers_page"]


def walkers_page(walkers: Sequence[Walker], *, title: str, subtitle: str,
                 tables: Sequence[str]) -> str:
    """The page of one run or of runs overlaid (ghosted colours when more than one)."""
    data = {"walkers": [w.data for w in walkers], "ghost": len(walkers) > 1,
            "colours": list(COLOURS[:len(walkers)])}
    return page(title=title, subtitle=subtitle, data=data, tables=tables)


def subtitle(s: Mapping[str, Any]) -> str:
    """One line about a run: controller, terrain, base, status, simulated time."""
    return (f"{s.get('controller', '?')} · {s.get('terrain', '?')} · {s.get('base', '?')} "
            f"base · {s.get('status', '?')} · {s.get('sim_time_s', 0.0):.3f} s simulated")


def run_page(directory: Path) -> str:
    """The page of a run's results directory."""
    w = load_walker(directory)
    toml = directory / "run.toml"
    return walkers_page(
        [w], title=f"exocosim run: {directory.resolve().name}", subtitle=subtitle(w.summary),
        tables=["<h2>summary</h2>", summary_table(w.summary),
                scenario_block(w.record, toml.read_text() if toml.is_file() else None)])

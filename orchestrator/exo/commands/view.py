"""``exocosim view RESULTS_DIR``: write the directory's ``report.html`` and open it."""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["register", "view"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``view`` parser."""
    p = subparsers.add_parser(
        "view", help="write and open the HTML report of a run, comparison or sweep",
        description="Write RESULTS_DIR/report.html, one self-contained page that works "
                    "offline: for a run, the walk replayed in 3D (the plant's own shapes) "
                    "with a timeline and linked plots; for a comparison, the runs overlaid; "
                    "for a sweep, a sortable, filterable table of its runs. Then open it in "
                    "the default browser.")
    p.add_argument("results", type=Path, metavar="RESULTS_DIR",
                   help="output directory of exocosim run, compare or sweep")
    p.add_argument("--no-open", action="store_true",
                   help="only write the report and print its path")
    p.set_defaults(func=view)


def view(args: argparse.Namespace) -> int:
    """Write the report; open it unless ``--no-open``; 0 when written."""
    from orchestrator.exo.report import write_report

    path = write_report(args.results)
    print(path)
    if not args.no_open:
        import webbrowser
        webbrowser.open(path.resolve().as_uri())
    return 0

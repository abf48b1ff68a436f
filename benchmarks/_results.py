"""Write a benchmark's measured numbers to ``docs/results/<name>.md`` for the docs site.

The docs pages include these files (myst ``{include}``), so a number in the manual is the
one a benchmark printed, with the commit and date it was measured at, never retyped.
"""

from __future__ import annotations

import datetime
import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

__all__ = ["RESULTS_DIR", "write_results"]

REPO = Path(__file__).resolve().parents[1]
RESULTS_DIR = REPO / "docs" / "results"


def _git(*args: str) -> str:
    r = subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, check=False)
    return r.stdout.strip() if r.returncode == 0 else ""


def _commit() -> str:
    """Short hash of HEAD, marked when tracked files differ from it ("unknown" outside git)."""
    head = _git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = _git("status", "--porcelain", "--untracked-files=no")
    return f"{head} + uncommitted changes" if dirty else head


def _cell(value: object) -> str:
    return str(value).replace("|", "\\|").replace("\n", " ")


def write_results(name: str, header: Sequence[str], rows: Sequence[Sequence[object]], *,
                  note: str = "") -> Path:
    """Write one Markdown table and where it was measured to ``docs/results/<name>.md``.

    Parameters
    ----------
    name : str
        File stem, e.g. ``"bench_plant"``.
    header : sequence of str
        Column titles.
    rows : sequence of sequences
        Table rows, each as long as ``header``; cells are formatted with ``str``.
    note : str, optional
        One paragraph printed under the table (conditions, targets).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    if any(len(r) != len(header) for r in rows):
        raise ValueError(f"{name}: every row needs {len(header)} cells")
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    command = " ".join(["python", "benchmarks/" + Path(sys.argv[0]).name, *sys.argv[1:]])
    lines = [
        f"<!-- written by benchmarks/_results.py from `{command}`; rerun it, do not edit -->",
        "",
        "| " + " | ".join(_cell(h) for h in header) + " |",
        "|" + "---|" * len(header),
        *("| " + " | ".join(_cell(c) for c in r) + " |" for r in rows),
        "",
        (f"Measured by `{command}` at commit `{_commit()}` on {now} "
         f"({os.cpu_count()} cores, load average {load:.1f})."),
    ]
    if note:
        lines += ["", note]
    RESULTS_DIR.mkdir(parents=True, exist_ok=True)
    path = RESULTS_DIR / f"{name}.md"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path

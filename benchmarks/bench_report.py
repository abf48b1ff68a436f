"""Size and speed of ``report.html`` for the default walk (issue 25's limits).

Usage::

    python benchmarks/bench_report.py [--repeat 3] [--no-write]

Runs the default walk once (``exocosim run --no-figures`` in a temporary directory), then,
best of ``--repeat``:

- write time: ``write_report`` on the results directory in this process (read the results,
  replay the frames in DART, the page), i.e. what ``run --report`` adds after the run;
- size of the file;
- open time: from ``page.goto`` to the page script's ``exoReport.ready`` (plotly.js parsed,
  the 3D scene and the five plots drawn) in headless Debian Chromium under Playwright, and
  beside it the same for a page holding plotly.js alone (the floor any such report pays);
  wall time and the page's main-thread CPU time (the wall time grows with the machine's
  load, which the table shows; the CPU time far less).

Limits: ≤ 15 MB, written ≤ 2 s after the run, open ≤ 3 s. Prints the figures and writes
``docs/results/bench_report.md``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _results import REPO, write_results

CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync"]


def _open_times(pages: list[Path], repeat: int) -> list[list[tuple[float, float]]]:
    """``(wall, cpu)`` [s] from ``goto`` to ``window.exoReport.ready`` of each page,
    ``repeat`` times, the pages taken in turn (so that both see the same load); ``cpu`` is
    the page's main-thread time (Chrome's ``TaskDuration`` in thread ticks), which the
    machine's load changes far less than the wall time."""
    from playwright.sync_api import sync_playwright

    out: list[list[tuple[float, float]]] = [[] for _ in pages]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=CHROMIUM_ARGS)
        for _ in range(repeat):
            for times, path in zip(out, pages):
                page = browser.new_page(viewport={"width": 1400, "height": 1500})
                cdp = page.context.new_cdp_session(page)
                cdp.send("Performance.enable", {"timeDomain": "threadTicks"})
                t0 = time.perf_counter()
                page.goto(path.resolve().as_uri())
                page.wait_for_function("window.exoReport && window.exoReport.ready",
                                       timeout=60000, polling=10)
                wall = time.perf_counter() - t0
                metrics = {m["name"]: m["value"]
                           for m in cdp.send("Performance.getMetrics")["metrics"]}
                times.append((wall, float(metrics["TaskDuration"])))
                page.close()
        browser.close()
    return out


def main() -> None:
    """Measure and print (see the module docstring)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-write", action="store_true", help="print only")
    args = ap.parse_args()
    sys.path.insert(0, str(REPO))
    from orchestrator.exo.report import write_report
    from orchestrator.exo.report.page import plotly_js

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "walk"
        env = {**os.environ, "PYTHONPATH": str(REPO)}
        subprocess.run([sys.executable, "-m", "orchestrator.cli", "run", "--no-figures",
                        "--out", str(out)], check=True, cwd=REPO, env=env,
                       stdout=subprocess.DEVNULL)
        writes = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            report = write_report(out)
            writes.append(time.perf_counter() - t0)
        size = report.stat().st_size
        floor = Path(tmp) / "plotly_only.html"
        floor.write_text(f"<!DOCTYPE html><html><head><script>{plotly_js()}</script></head>"
                         "<body><script>window.exoReport = {ready: true}</script></body>"
                         "</html>")
        opens, floors = _open_times([report, floor], args.repeat)
    wall = [w for w, _ in opens]
    rows = [("report.html size [MB]", f"{size / 1e6:.2f}", "≤ 15 (MiB)"),
            ("write after the run [s], best", f"{min(writes):.2f}", "≤ 2"),
            ("open in Chromium to ready [s], best", f"{min(wall):.2f}", "≤ 3"),
            ("open in Chromium to ready [s], worst", f"{max(wall):.2f}", ""),
            ("... its main-thread CPU [s], best", f"{min(c for _, c in opens):.2f}", ""),
            ("a page of plotly.js alone [s], best", f"{min(w for w, _ in floors):.2f}", ""),
            ("... its main-thread CPU [s], best", f"{min(c for _, c in floors):.2f}", ""),
            ("load average (1 min) after", f"{os.getloadavg()[0]:.1f}", "(2 cores)")]
    for name, value, limit in rows:
        print(f"{name:40s} {value:>8s}  {limit}")
    if not args.no_write:
        write_results("bench_report", ("figure", "measured", "limit"), rows,
                      note=f"The default walk (`exocosim run --no-figures`), best of "
                           f"{args.repeat}; headless Debian Chromium, software WebGL.")


if __name__ == "__main__":
    main()

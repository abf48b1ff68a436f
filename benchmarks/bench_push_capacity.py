"""Push capacity of every law on both plant presets, step adjustment off and on:
``exocosim push-capacity`` per preset (ideal to 5 N·s, harmonic-drive to 10 N·s, 0 and
20 kg, four directions), then one table and one polar plot of both.

Writes ``docs/results/push_capacity.md`` and ``docs/figures/push_capacity.png``. Not a
timed benchmark; the walks are chaotic, so a capacity moves by about a bracket from one
CPU to the next (``docs/results/spread.md``).

    python benchmarks/bench_push_capacity.py [--workers 2] [--out DIR]
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PRESETS = (("ideal", 5.0), ("harmonic-drive", 10.0))
"""Each preset and its bisection tolerance [N·s]."""


def main() -> int:
    """Run (or resume) both presets' bisections, then write the table and the figure."""
    from orchestrator.exo.push.capacity import read_results
    from orchestrator.exo.push.figure import write_polar_figure

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "push_capacity")
    args = ap.parse_args()
    tables, cells = [], []
    for preset, tol in PRESETS:
        out = args.out / preset
        cmd = [sys.executable, "-m", "orchestrator.cli", "push-capacity", "--actuators", preset,
               "--tolerance", str(tol), "--max-impulse", "80", "--workers", str(args.workers),
               "--resume", "--no-plots", "--out", str(out)]
        subprocess.run(cmd, check=True, cwd=ROOT)
        res, setup = read_results(out / "push_capacity.json")
        cells += res
        tables.append((out / "push_capacity.md").read_text(encoding="utf-8"))
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], check=True, capture_output=True,
                            text=True, cwd=ROOT).stdout.strip()
    md = ROOT / "docs" / "results" / "push_capacity.md"
    md.write_text(f"# Push capacity (benchmarks/bench_push_capacity.py, commit {commit})\n\n"
                  "Survived = `walk_success`; \"≥\" = the largest impulse tried (80 N·s) "
                  "survived; each cell one bisection (its walks in push_capacity.json).\n\n"
                  + "\n".join(tables), encoding="utf-8")
    fig = write_polar_figure(cells, setup, ROOT / "docs" / "figures" / "push_capacity.png")
    print(f"wrote {md} and {fig}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

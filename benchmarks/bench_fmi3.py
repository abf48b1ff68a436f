"""FMI 3.0 against FMI 2.0: the plant FMU's round trip per step, and the default walk.

1. Per step: ``ExoPlant3.fmu`` and ``ExoPlant.fmu`` settled standing exactly as in
   :mod:`bench_plant` (1 s under a joint PD), then timed in interleaved rounds of ``BLOCK``
   round trips (13 inputs set, DoStep, 62 + 3 outputs read: one call per type through the
   engine's FMI clients; FMI 3 moves the arrays ``tau``, ``q`` … as one value reference
   each) from the same saved FMU state. Fastest block, wall and this thread's CPU time.
2. The default walk (``exocosim run``, figures off) through each FMU: whether the two
   results.csv are byte-identical, and the largest |Δ| over all recorded values.

Writes ``docs/results/bench_fmi3.md``.
Run: ``python benchmarks/bench_fmi3.py [--rounds N] [--dist dist]`` (``bash build_fmu.sh``
first).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from bench_plant import BLOCK, block_fmu, settled_fmu, settled_plant

REPO = Path(__file__).resolve().parents[1]


def per_step(dist: Path, rounds: int) -> dict[str, tuple[float, float]]:
    """Fastest (wall, CPU) µs per round trip of each FMU."""
    plant, tau = settled_plant()
    q0 = np.array(plant.params.q0)
    fmus = {v: settled_fmu(dist / f"ExoPlant{'3' if v == 'FMI 3.0' else ''}.fmu", q0)
            for v in ("FMI 2.0", "FMI 3.0")}
    times: dict[str, list[tuple[float, float]]] = {v: [] for v in fmus}
    try:
        for _ in range(rounds):
            for v, (fmu, saved, t) in fmus.items():
                times[v].append(block_fmu(fmu, saved, t, tau))
    finally:
        for fmu, saved, _ in fmus.values():
            fmu.fmi.free_fmu_state(saved)  # type: ignore[arg-type]
            fmu.free()
    return {v: (min(w for w, _ in ts) / BLOCK * 1e6, min(c for _, c in ts) / BLOCK * 1e6)
            for v, ts in times.items()}


def walk(dist: Path) -> tuple[bool, float, int]:
    """(byte-identical, max |Δ|, rows) of the default walk through the two FMUs."""
    from orchestrator.cosim.recording import read_csv

    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in ("ExoPlant", "ExoPlant3"):
            cfg = Path(tmp, f"{name}.toml")
            cfg.write_text(f'[plant]\nfmu = "{dist.resolve() / name}.fmu"\n'
                           "[output]\nfigures = false\n")
            subprocess.run([sys.executable, "-c", "from orchestrator.cli import run; run()",
                            "run", "--config", str(cfg), "--out", str(Path(tmp, name))],
                           cwd=REPO, check=True, capture_output=True)
            out.append(Path(tmp, name, "results.csv"))
        same = out[0].read_bytes() == out[1].read_bytes()
        a, b = read_csv(out[0]), read_csv(out[1])
        delta = max(float(np.max(np.abs(a[n].astype(float) - b[n].astype(float))))
                    for n in a.dtype.names or ())
    return same, delta, len(a)


def main() -> int:
    """Measure, print and write docs/results/bench_fmi3.md."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--dist", type=Path, default=REPO / "dist")
    a = p.parse_args()
    for name in ("ExoPlant", "ExoPlant3"):
        if not (a.dist / f"{name}.fmu").is_file():
            raise SystemExit(f"{a.dist / name}.fmu does not exist (bash build_fmu.sh)")
    us = per_step(a.dist, a.rounds)
    same, delta, rows = walk(a.dist)
    two = us["FMI 2.0"]
    for v, (w, c) in us.items():
        print(f"{v}: {w:7.1f} us wall | {c:7.1f} us CPU per round trip "
              f"({w / two[0]:.2f} / {c / two[1]:.2f} of FMI 2.0)")
    print(f"default walk: {rows} rows, byte-identical {same}, max |delta| {delta:g}")
    from _results import write_results  # benchmarks/_results.py
    rows_out: list[list[object]] = [
        [f"plant FMU round trip, {v}", f"{w:.1f}", f"{c:.1f}",
         f"{w / two[0]:.2f} / {c / two[1]:.2f}"] for v, (w, c) in us.items()]
    rows_out.append([f"default walk, {rows} rows: results.csv FMI 3 vs FMI 2",
                     "byte-identical" if same else "differs", f"max abs diff {delta:g}", ""])
    write_results("bench_fmi3", ("measure", "µs per step, wall", "µs per step, CPU",
                                 "ratio to FMI 2.0, wall / CPU"), rows_out,
                  note=(f"Standing, floating base, dt = 1 ms; {a.rounds} interleaved rounds "
                        f"of {BLOCK} round trips (13 inputs, DoStep, 62 + 3 outputs), "
                        "fastest block. The walk row's two middle cells are the comparison, "
                        "not times."))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Cost of running an FMU isolated (child process) vs in process, µs per communication step.

Three measurements, each variant interleaved with the others ``--repeat`` times (median),
after the floor: a bare pipe ping-pong between two processes (one wake-up each way, what
any isolation pays per step on this machine at this load):

1. ``Gain.fmu``, the tiny test FMU: the round trip itself (the FMU does almost nothing);
2. ``ExoPlant.fmu`` alone, fixed base, zero torques, every output read each step;
3. the default walk (``exocosim run`` scenario: floating base, planned gait, TDE-iPIDESMC),
   the whole closed loop, to ``--walk-stop`` seconds.

Variants: in process, isolated with values in shared memory (``shm``), isolated with values
in the pipe frames (``pipe``); the walk runs through :func:`run_scenario` with the plant
opened as each variant. Only the stepping loop is timed (progress stamps after ``--warm``
steps): loading, instantiation and the child's start are excluded. Run on demand::

    python benchmarks/bench_isolation.py [--steps 2000] [--warm 200] [--repeat 3]
                                         [--walk-stop 3.0] [--json FILE]

Prints one line per variant with the ratio to in process; ``--json`` also writes them.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

__all__ = ["main"]

VARIANTS = ("in-process", "isolated shm", "isolated pipe")


def _open(variant: str, fmu: Path) -> Any:
    from orchestrator.cosim.fmu_component import FMUComponent
    from orchestrator.cosim.isolated import IsolatedFMUComponent
    if variant == "in-process":
        return FMUComponent("plant", fmu)
    return IsolatedFMUComponent("plant", fmu, transport=variant.split()[1])


def _stamps() -> tuple[dict[int, float], Callable[..., None]]:
    stamps: dict[int, float] = {}

    def progress(k: int, *_: object) -> None:
        stamps[k] = time.perf_counter()
    return stamps, progress


def _per_step(stamps: dict[int, float], warm: int) -> float:
    ks = sorted(k for k in stamps if k >= warm)
    return (stamps[ks[-1]] - stamps[ks[0]]) / (ks[-1] - ks[0]) * 1e6


def _alone(variant: str, fmu: Path, params: dict[str, object], warm: int, n: int) -> float:
    from orchestrator.cosim.master import Master, MasterConfig
    h = 1e-3
    stamps, progress = _stamps()
    master = Master([_open(variant, fmu)], [], config=MasterConfig(step=h, stop_time=(warm + n) * h),
                    start_values={"plant": params}, outputs=["plant.*"])
    res = master.run(progress=progress, progress_every=100)
    if res.status != "completed":
        raise RuntimeError(f"{variant}: {res.status} {res.reason}")
    return _per_step(stamps, warm)


def _walk(variant: str, stop: float, warm: int) -> float:
    from orchestrator.exo.scenario import build as build_mod
    from orchestrator.exo.scenario import load_scenario, run_scenario
    scenario = load_scenario(None, {"master": {"stop_time": stop},
                                    "output": {"figures": False}})
    original = build_mod.open_plant
    build_mod.open_plant = lambda sc, path: _open(variant, Path(path))  # type: ignore
    try:
        stamps, progress = _stamps()
        sr = run_scenario(scenario, progress=progress)
    finally:
        build_mod.open_plant = original
    if sr.result.status not in ("completed",):
        raise RuntimeError(f"walk {variant}: {sr.result.status} {sr.result.reason}")
    return _per_step(stamps, warm)


def _ping_pong(n: int = 5000) -> float:
    """The floor: µs per 20-byte round trip between this process and a fork of it."""
    import os
    r1, w1 = os.pipe()
    r2, w2 = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(w1)
        os.close(r2)
        while (b := os.read(r1, 64)):
            os.write(w2, b)
        os._exit(0)
    os.close(r1)
    os.close(w2)
    t0 = time.perf_counter()
    for _ in range(n):
        os.write(w1, b"x" * 20)
        os.read(r2, 64)
    us = (time.perf_counter() - t0) / n * 1e6
    os.close(w1)
    os.close(r2)
    os.waitpid(pid, 0)
    return us


def _measure(label: str, fn: Callable[[str], float], repeat: int) -> dict[str, Any]:
    samples: dict[str, list[float]] = {v: [] for v in VARIANTS}
    for _ in range(repeat):
        for v in VARIANTS:
            samples[v].append(fn(v))
    med = {v: statistics.median(s) for v, s in samples.items()}
    print(label)
    for v in VARIANTS:
        runs = ", ".join(f"{x:.1f}" for x in samples[v])
        print(f"  {v:14s} {med[v]:8.1f} µs/step  x{med[v] / med['in-process']:.3f}"
              f"   (runs: {runs})")
    iso = {v: med[v] for v in VARIANTS[1:]}
    best = min(iso, key=iso.__getitem__)
    print(f"  faster transport: {best.split()[1]}")
    return {"label": label, "us_per_step": med, "samples": samples,
            "ratio_to_in_process": {v: med[v] / med["in-process"] for v in VARIANTS},
            "faster_transport": best.split()[1]}


def main(argv: list[str] | None = None) -> int:
    """Run the three measurements; print (and optionally write) µs per step and ratios."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--warm", type=int, default=200, help="warm-up steps (not timed)")
    p.add_argument("--steps", type=int, default=2000, help="timed steps (FMU alone)")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--walk-stop", type=float, default=3.0, help="walk length [s]")
    p.add_argument("--json", type=Path, default=None, help="also write the figures here")
    args = p.parse_args(argv)
    from pythonfmu.builder import FmuBuilder

    from orchestrator.exo.scenario.build import ensure_exo_fmu
    exo = ensure_exo_fmu()
    tmp = Path(tempfile.mkdtemp(prefix="bench-isolation-"))
    script = Path(__file__).resolve().parents[1] / "tests/orchestrator/fmus/Gain.py"
    gain = Path(FmuBuilder.build_FMU(script, dest=tmp))
    floor = statistics.median(_ping_pong() for _ in range(args.repeat))
    print(f"pipe ping-pong between two processes: {floor:.1f} µs per round trip")
    results = [
        _measure(f"Gain.fmu (round trip only), h = 1 ms, {args.steps} steps",
                 lambda v: _alone(v, gain, {}, args.warm, args.steps), args.repeat),
        _measure(f"ExoPlant.fmu alone (base = fixed), h = 1 ms, {args.steps} steps",
                 lambda v: _alone(v, exo, {"base": "fixed"}, args.warm, args.steps),
                 args.repeat),
        _measure(f"default walk to t = {args.walk_stop:g} s (closed loop), h = 1 ms",
                 lambda v: _walk(v, args.walk_stop, args.warm), args.repeat),
    ]
    if args.json is not None:
        args.json.write_text(json.dumps({
            "benchmark": "benchmarks/bench_isolation.py", "argv": argv or [],
            "python": platform.python_version(), "machine": platform.machine(),
            "when": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
            "load_average": list(__import__("os").getloadavg()),
            "ping_pong_us": floor, "results": results},
            indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""µs per communication step: our master vs fmpy.simulate_fmu vs libcosim, same plant FMU.

All three run ``dist/ExoPlant.fmu`` (built if missing) with constant (zero) torque inputs,
the same parameters and step, recording every output each step (ours and fmpy record all
outputs; libcosim's last-value observer reads all variables). Only the stepping loop is timed
(after ``--warm`` warm-up steps, over ``--steps`` steps; ours by its progress callback, fmpy by
its ``step_finished`` callback, libcosim around ``execution.step(n)``), so extraction,
instantiation and DART model building are excluded. The three masters run interleaved,
``--repeat`` times; the median is reported. Run on demand::

    python benchmarks/bench_master.py [--base fixed|floating] [--step 0.001] [--warm 200]
                                      [--steps 2000] [--repeat 3]

Prints one line per master and the ratios of ours to the others, measured in this run.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

__all__ = ["main"]


def _ours(fmu: Path, params: dict[str, object], h: float, warm: int, n: int) -> float:
    from orchestrator.cosim.fmu_component import FMUComponent
    from orchestrator.cosim.master import Master, MasterConfig
    stamps: dict[int, float] = {}

    def progress(k: int) -> None:
        stamps[k] = time.perf_counter()

    comp = FMUComponent("plant", fmu)
    master = Master([comp], [], config=MasterConfig(step=h, stop_time=(warm + n) * h),
                    start_values={"plant": params}, outputs=["plant.*"])
    res = master.run(progress=progress, progress_every=warm)
    end = time.perf_counter()
    if res.status != "completed":
        raise RuntimeError(f"our master: {res.status} {res.reason}")
    # the last tick is evaluated and recorded but not stepped: it is part of the loop cost
    return (end - stamps[warm]) / n


def _fmpy(fmu: Path, params: dict[str, object], h: float, warm: int, n: int) -> float:
    import fmpy
    stamps: list[float] = []

    def step_finished(t: float, recorder: object) -> bool:
        stamps.append(time.perf_counter())
        return True

    fmpy.simulate_fmu(str(fmu), stop_time=(warm + n) * h, step_size=h, output_interval=h,
                      start_values=params, fmi_type="CoSimulation",
                      step_finished=step_finished)
    end = time.perf_counter()
    if len(stamps) < warm + n:
        raise RuntimeError(f"fmpy: {len(stamps)} steps for {warm + n}")
    return (end - stamps[warm - 1]) / (len(stamps) - warm)


def _libcosim(fmu: Path, params: dict[str, object], h: float, warm: int, n: int) -> float:
    import fmpy
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave
    log_output_level(CosimLogLevel.ERROR)
    md = fmpy.read_model_description(str(fmu))
    vr = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    ex = CosimExecution.from_step_size(step_size=round(h * 1e9))
    slave = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="plant"))
    for name, value in params.items():
        ref, typ = vr[name]
        if typ == "String":
            ex.string_initial_value(slave, ref, str(value))
        elif typ == "Real":
            ex.real_initial_value(slave, ref, float(value))
        elif typ == "Integer":
            ex.integer_initial_value(slave, ref, int(value))
        else:
            ex.boolean_initial_value(slave, ref, bool(value))
    ex.add_observer(CosimObserver.create_last_value())
    if not ex.step(warm):
        raise RuntimeError("libcosim: warm-up steps failed")
    t0 = time.perf_counter()
    ok = ex.step(n)
    wall = time.perf_counter() - t0
    if not ok:
        raise RuntimeError("libcosim: steps failed")
    return wall / n


def per_step(run: Callable[[Path, dict[str, object], float, int, int], float], fmu: Path,
             params: dict[str, object], h: float, warm: int, n: int) -> float:
    """Loop time per step after ``warm`` warm-up steps, over ``n`` steps [µs]."""
    return run(fmu, params, h, warm, n) * 1e6


def _compare(label: str, fmu: Path, params: dict[str, object],
             args: argparse.Namespace) -> dict[str, float]:
    print(f"{label}, h = {args.step * 1e3:g} ms, {args.steps} timed steps after "
          f"{args.warm}, median of {args.repeat}")
    masters = (("ours", _ours), ("fmpy.simulate_fmu", _fmpy), ("libcosim", _libcosim))
    samples: dict[str, list[float]] = {name: [] for name, _ in masters}
    for _ in range(args.repeat):
        for name, fn in masters:
            samples[name].append(per_step(fn, fmu, params, args.step, args.warm, args.steps))
    results = {name: statistics.median(v) for name, v in samples.items()}
    for name, v in results.items():
        spread = ", ".join(f"{x:.1f}" for x in samples[name])
        print(f"  {name:18s} {v:8.1f} µs/step   (runs: {spread})")
    for other in ("fmpy.simulate_fmu", "libcosim"):
        print(f"  ours / {other:18s} = {results['ours'] / results[other]:.3f}")
    return results


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print µs per step and the ratios."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--base", choices=("fixed", "floating"), default="fixed")
    p.add_argument("--step", type=float, default=1e-3, help="communication step [s]")
    p.add_argument("--warm", type=int, default=200, help="warm-up steps (not timed)")
    p.add_argument("--steps", type=int, default=2000, help="timed steps")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--fmu", type=Path, default=None, help="default dist/ExoPlant.fmu")
    p.add_argument("--no-tiny", action="store_true",
                   help="skip the tiny test FMU that isolates the masters' overhead")
    args = p.parse_args(argv)
    from orchestrator.exo.scenario.build import ensure_exo_fmu
    src = args.fmu or ensure_exo_fmu()
    tmp = Path(tempfile.mkdtemp(prefix="bench-master-"))
    try:
        cases = [(f"{src.name} (base = {args.base})", Path(shutil.copy(src, tmp / src.name)),
                  {"base": args.base} if args.fmu is None else {})]
        if not args.no_tiny:
            from pythonfmu.builder import FmuBuilder
            script = Path(__file__).resolve().parents[1] / "tests/orchestrator/fmus/Gain.py"
            cases.append(("Gain.fmu (tiny test FMU: master overhead)",
                          Path(FmuBuilder.build_FMU(script, dest=tmp)), {}))
        measured = [(label, _compare(label, fmu, params, args)) for label, fmu, params in cases]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_master", ("FMU", "ours [µs/step]", "fmpy.simulate_fmu [µs/step]",
                                   "libcosim [µs/step]", "ours/fmpy", "ours/libcosim"),
                  [(label, f"{r['ours']:.1f}", f"{r['fmpy.simulate_fmu']:.1f}",
                    f"{r['libcosim']:.1f}", f"{r['ours'] / r['fmpy.simulate_fmu']:.2f}",
                    f"{r['ours'] / r['libcosim']:.2f}") for label, r in measured],
                  note=f"Master loop only: {args.steps} steps after {args.warm} warm-up, "
                       f"h = {args.step * 1e3:g} ms, constant zero inputs, all outputs "
                       f"recorded; median of {args.repeat} interleaved runs.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

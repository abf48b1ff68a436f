"""µs per step: the walking controller in process vs as ExoController.fmu (target <= 1.2x).

Both variants compute the same thing from the same measurements: the plant outputs of a
recorded in-process walk (``--stop`` seconds, replayed sample by sample), the stabiliser and
the joint law (``--controller``). Timed per block of ``--block`` samples, fastest block, in
``--repeat`` interleaved rounds; each round starts both controllers fresh:

- *in process*: :class:`controller_fmu.core.ExoController` ``step`` (the same calls the
  orchestrator's stabiliser and controller blocks make);
- *FMU*: ``ExoController.fmu`` through our master's FMU component, one FMI call per type
  (39 inputs ``fmi2SetReal``, ``fmi2DoStep``, 20 outputs ``fmi2GetReal``).

The closed loop is timed too: ``exocosim run`` (plant FMU + in-process controller) against
the exported SSP under our master (plant FMU + controller FMU), µs per communication step
over the whole walk. Wall clock and this thread's CPU time; on the shared machine take the
CPU column. Run on demand::

    python benchmarks/bench_controller_fmu.py [--stop 2] [--block 200] [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np

__all__ = ["main"]


def _measurements(stop: float, controller: str) -> tuple[np.ndarray, np.ndarray]:
    """(t, X): sample times [s] and the controller inputs recorded on an in-process walk."""
    from controller_fmu.variables import INPUTS
    from orchestrator.exo.scenario import run_scenario, scenario_from_mapping
    sc = scenario_from_mapping({"master": {"stop_time": stop}, "output": {"figures": False},
                                "controller": {"type": controller}})
    rec = run_scenario(sc).result.records
    return rec["time"], np.column_stack([rec[f"plant.{n}"] for n, _ in INPUTS])


def _blocks(step: object, t: np.ndarray, X: np.ndarray, block: int) -> tuple[float, float]:
    """Fastest (wall, cpu) µs per sample over blocks of ``block`` samples."""
    best_w = best_c = float("inf")
    for s in range(0, len(t) - block + 1, block):
        w0, c0 = time.perf_counter(), time.thread_time()
        for k in range(s, s + block):
            step(float(t[k]), X[k])  # type: ignore[operator]
        best_w = min(best_w, (time.perf_counter() - w0) / block * 1e6)
        best_c = min(best_c, (time.thread_time() - c0) / block * 1e6)
    return best_w, best_c


def _in_process(controller: str, h: float) -> object:
    from controller.gait.config import GaitConfig
    from controller_fmu.core import ExoController
    from controller_fmu.settings import ControllerSettings
    core = ExoController(ControllerSettings(controller_type=controller, dt=h,
                                            gait=GaitConfig()))
    return core.step


def _fmu(path: Path, controller: str, h: float) -> tuple[object, object]:
    from controller_fmu.variables import INPUTS
    from orchestrator.cosim.fmu_component import FMUComponent
    comp = FMUComponent("controller", path)
    comp.bind([n for n, _ in INPUTS], [f"tau[{i}]" for i in range(1, 11)]
              + [f"q_ref[{i}]" for i in range(1, 11)])
    comp.setup(0.0, None)
    comp.set_start({"controller_type": controller, "dt": h})
    comp.initialize()

    def step(t: float, x: np.ndarray) -> None:
        comp.u[:] = x
        comp.write_inputs()
        comp.do_step(t, h)
        comp.read_outputs()
    return step, comp


def _closed_loop(stop: float, controller: str, ssp: Path) -> tuple[float, float]:
    """µs per communication step (wall): exocosim run vs the SSP under our master."""
    from orchestrator.cosim.ssp.load import run_ssp
    from orchestrator.exo.scenario import run_scenario, scenario_from_mapping
    sc = scenario_from_mapping({"master": {"stop_time": stop}, "output": {"figures": False},
                                "controller": {"type": controller}})
    a = run_scenario(sc).result
    b = run_ssp(ssp, record=["plant.q[*]"])
    return a.wall_time / a.n_steps * 1e6, b.wall_time / b.n_steps * 1e6


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print one line per variant and the ratios."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--stop", type=float, default=2.0)
    p.add_argument("--block", type=int, default=200)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--controller", default="tde-ipidesmc")
    args = p.parse_args(argv)
    from orchestrator.exo.scenario import scenario_from_mapping
    from orchestrator.exo.ssp_export import ensure_controller_fmu, export_ssp
    h = 1e-3
    t, X = _measurements(args.stop, args.controller)
    fmu = ensure_controller_fmu()
    best = {"in process": [np.inf, np.inf], "FMU": [np.inf, np.inf]}
    for _ in range(args.repeat):
        w, c = _blocks(_in_process(args.controller, h), t, X, args.block)
        best["in process"] = [min(best["in process"][0], w), min(best["in process"][1], c)]
        step, comp = _fmu(fmu, args.controller, h)
        try:
            w, c = _blocks(step, t, X, args.block)
        finally:
            comp.terminate()
            comp.free()
        best["FMU"] = [min(best["FMU"][0], w), min(best["FMU"][1], c)]
    for name, (w, c) in best.items():
        print(f"controller step, {name:10s}: {w:7.1f} µs wall | {c:7.1f} µs CPU")
    print(f"ratio FMU / in process: {best['FMU'][0] / best['in process'][0]:.3f} wall | "
          f"{best['FMU'][1] / best['in process'][1]:.3f} CPU (target <= 1.2)")
    with tempfile.TemporaryDirectory() as tmp:
        sc = scenario_from_mapping({"master": {"stop_time": args.stop},
                                    "output": {"figures": False},
                                    "controller": {"type": args.controller}})
        ssp = export_ssp(sc, Path(tmp) / "walk.ssp", controller_fmu=fmu)
        a, b = _closed_loop(args.stop, args.controller, ssp)
    print(f"closed loop per step (wall): exocosim run {a:.1f} µs, SSP (controller FMU) "
          f"{b:.1f} µs, ratio {b / a:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

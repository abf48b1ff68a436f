"""``exocosim optimize-gait``: the planner's evolutionary optimisation, evaluated on Dask."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from orchestrator.exo.commands import _common

__all__ = ["optimize_gait_command", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``optimize-gait`` parser."""
    p = subparsers.add_parser(
        "optimize-gait", help="optimise x_sd, x_ed, y_sd, y_ed (differential evolution on Dask)",
        description="Differential evolution over the hip offsets x_sd, x_ed, y_sd, y_ed "
                    "[m] of the scenario's [gait]. Each generation's evaluations are mapped "
                    "over a Dask client (local cluster or --scheduler). Default fitness: the "
                    "planned ZMP's cost J (paper Eq. 15-18) with a support-margin penalty; "
                    "--in-physics: a co-simulated walk in the DART plant per candidate "
                    "(fell or not, measured CoP margin, tracking error). Writes "
                    "DIR/optimum.json and DIR/gait.toml.")
    p.add_argument("--config", type=Path, default=None, metavar="FILE.toml",
                   help="scenario file whose [gait] and [plant] parameters are used "
                        "(default: the default scenario)")
    p.add_argument("--in-physics", action="store_true",
                   help="measure each candidate in the DART plant (slow: one walk each)")
    _common.add_cluster_options(p)
    p.add_argument("--maxiter", type=int, default=None, metavar="N",
                   help="generations (default 30 planned, 5 in physics)")
    p.add_argument("--popsize", type=int, default=None, metavar="N",
                   help="population per parameter (default 10 planned, 3 in physics)")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    _common.add_out_option(p, "optimize")
    p.set_defaults(func=optimize_gait_command)


def _document(path: Path | None) -> tuple[dict[str, Any], str]:
    from orchestrator.cosim.sweep.spec import SweepSpec
    from orchestrator.exo.sweep.plan import base_document

    if path is None:
        return {}, str(Path.cwd())
    return base_document(SweepSpec(base=path)), str(path.parent.resolve())


def optimize_gait_command(args: argparse.Namespace) -> int:
    """Run the optimisation; prints the optimum and writes DIR/optimum.json, DIR/gait.toml."""
    import numpy as np
    from scipy.optimize import differential_evolution

    from controller.gait.optimize import DEFAULT_BOUNDS, PARAM_NAMES, optimize_gait
    from controller.gait.planner import plan_gait
    from orchestrator.cosim.files import write_json, write_toml
    from orchestrator.cosim.sweep.dask_map import DaskMap
    from orchestrator.exo.scenario import load_scenario
    from orchestrator.exo.scenario.build import EXO_PARAM_KEYS, ensure_exo_fmu
    from orchestrator.exo.sweep.gait_fitness import PhysicsFitness
    from plant_fmu.params import ExoParams

    _common.check_counts(args, "workers", "maxiter", "popsize")
    _common.check_retries(args)
    scenario = load_scenario(args.config)
    if scenario.gait is None:
        raise ValueError(f"{args.config}: the scenario has no [gait] (a CSV reference "
                         "cannot be optimised)")
    params = ExoParams(**{k: v for k, v in scenario.plant.parameters.items()
                          if k in EXO_PARAM_KEYS})
    gait = scenario.gait
    maxiter = args.maxiter or (5 if args.in_physics else 30)
    popsize = args.popsize or (3 if args.in_physics else 10)
    if args.in_physics and scenario.plant.fmu is None:
        ensure_exo_fmu()  # build once here, not in every worker at the same time
    t0 = time.perf_counter()
    with _common.cluster_client(args) as client:
        if not args.in_physics:
            res = optimize_gait(gait, params, seed=args.seed, maxiter=maxiter,
                                popsize=popsize, workers=DaskMap(client, retries=args.retries))
            best = res.x
            report: dict[str, Any] = {
                "mode": "planned-zmp", "x": best, "J": res.J, "J_start": res.J_start,
                "min_margin_m": res.min_margin, "min_margin_start_m": res.min_margin_start,
                "objective": res.objective, "objective_start": res.objective_start,
                "nfev": res.nfev}
        else:
            doc, base_dir = _document(args.config)
            t_end = scenario.master.stop_time or float(plan_gait(gait, params).t[-1])
            fitness = PhysicsFitness(doc, base_dir, PARAM_NAMES, t_end)
            lo = np.array([b[0] for b in DEFAULT_BOUNDS])
            hi = np.array([b[1] for b in DEFAULT_BOUNDS])
            x0 = np.clip([getattr(gait, n) for n in PARAM_NAMES], lo, hi)
            res_de = differential_evolution(fitness, bounds=list(DEFAULT_BOUNDS),
                                            seed=args.seed, maxiter=maxiter, popsize=popsize,
                                            x0=x0, polish=False, updating="deferred",
                                            workers=DaskMap(client, chunked=False,
                                                            retries=args.retries))
            start_f, best_f = client.gather(client.map(fitness.details, [x0, res_de.x],
                                                       pure=False))
            best = {n: float(v) for n, v in zip(PARAM_NAMES, res_de.x)}
            report = {"mode": "in-physics", "x": best, "fitness": float(res_de.fun),
                      "start": {"x": dict(zip(PARAM_NAMES, map(float, x0))), **start_f},
                      "best": best_f, "nfev": int(res_de.nfev)}
    report.update({"seed": args.seed, "maxiter": maxiter, "popsize": popsize,
                   "bounds_m": [list(b) for b in DEFAULT_BOUNDS],
                   "wall_time_s": time.perf_counter() - t0})
    args.out.mkdir(parents=True, exist_ok=True)
    write_json(args.out / "optimum.json", report)
    write_toml(args.out / "gait.toml", {"gait": best},
               header="# exocosim optimize-gait: the optimum hip offsets [m]; paste into a "
                      "scenario\n")
    xs = ", ".join(f"{k} = {v:.4f}" for k, v in best.items())
    score = (f"J = {report['J']:.3e} m² (start {report['J_start']:.3e})"
             if not args.in_physics else
             f"fitness = {report['fitness']:.4f} (start {report['start']['fitness']:.4f})")
    print(f"optimum ({report['mode']}, {report['nfev']} evaluations, "
          f"{report['wall_time_s']:.1f} s): {xs} m; {score} -> {args.out}")
    return 0

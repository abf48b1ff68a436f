"""``exocosim tune``: equal-effort tuning of PID, TDE-iPID and TDE-iPIDESMC with Optuna on Dask.

See ``docs/tuning.md`` and :mod:`orchestrator.exo.tuning`.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

from controller.kinds import KINDS
from orchestrator.exo.commands import _common

__all__ = ["DEFAULT_BUDGET", "register", "tune_command"]

DEFAULT_BUDGET = 240
"""Walks per law by default: 60 trials × 4 training walks (measured in docs/tuning.md:
``--controller all`` takes under 30 min on the 2-core development machine)."""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``tune`` parser."""
    p = subparsers.add_parser(
        "tune", help="tune the joint controllers' gains (Optuna TPE, walks on Dask)",
        description="Search each law's gains (one log-scale factor per gain family and joint "
                    "type, 0.1-100 x the default; the first trials scale all gains by 1, 3, "
                    "10, 0.3, 30) with Optuna's seeded TPE sampler; every "
                    "candidate walks every training scenario on Dask. The same budget, seed "
                    "policy and search width for every law. Writes DIR/tuned.toml (use it as "
                    "'exocosim run --tuning DIR/tuned.toml'), DIR/tune.csv, "
                    "DIR/convergence_<law>.png and the study DIR/optuna.journal.")
    p.add_argument("--controller", default="all", metavar="LAW",
                   help=f"{', '.join(KINDS)} or all (default all, one after another)")
    p.add_argument("--budget", type=int, default=DEFAULT_BUDGET, metavar="N",
                   help=f"walks per law (trials = N // training walks; default "
                        f"{DEFAULT_BUDGET})")
    p.add_argument("--config", type=Path, default=None, metavar="SCENARIO.toml",
                   help="base scenario the training cases are applied over (default: the "
                        "default walk)")
    p.add_argument("--cases", default=None, metavar="NAME[,NAME]",
                   help="training cases to use (default all: nominal, payload-20kg, "
                        "push-lateral, stairs-0.10m)")
    p.add_argument("--tuning", default=None, metavar="FILE",
                   help="tuning file whose gains the search is centred on (default: the "
                        "scenario's [controller] tuning, else the packaged procedure)")
    _common.add_cluster_options(p)
    _common.add_out_option(p, "tune")
    p.add_argument("--resume", action="store_true",
                   help="continue the studies stored in DIR (no trial is walked again)")
    _common.add_retry_failed_option(p)
    p.add_argument("--seed", type=int, default=0, help="sampler seed (default 0)")
    p.add_argument("--actuators", choices=("ideal", "harmonic-drive"), default=None,
                   help="actuator preset of the plant tuned on (overrides the base "
                        "scenario's [plant] actuators; written into tuned.toml)")
    p.add_argument("--no-plots", action="store_true", help="write no convergence plots")
    p.set_defaults(func=tune_command)


def tune_command(args: argparse.Namespace) -> int:
    """Validate everything, then tune each law in turn; 0 when every law has its trials."""
    from controller.tuning import load_tuning
    from orchestrator.exo.scenario.build import ensure_exo_fmu
    from orchestrator.exo.tuning.report import (
        write_convergence_plot,
        write_trials_csv,
        write_tuned_toml,
    )
    from orchestrator.exo.tuning.setup import base_of, center_tuning, law_setups, parse_laws
    from orchestrator.exo.tuning.study import open_storage, study_name, tune_law

    laws = parse_laws(args.controller)
    _common.check_counts(args, "workers")
    _common.check_retries(args)
    base, base_dir = base_of(args.config)
    if args.actuators is not None:
        base.setdefault("plant", {})["actuators"] = args.actuators
    from orchestrator.exo.scenario.plant_section import DEFAULT_ACTUATORS
    actuators = str(base.get("plant", {}).get("actuators", DEFAULT_ACTUATORS))
    tuning = center_tuning(args.tuning, base)
    cases = [c.strip() for c in args.cases.split(",") if c.strip()] if args.cases else None
    setups = law_setups(laws, base=base, base_dir=base_dir, cases=cases, tuning=tuning,
                        budget=args.budget, seed=args.seed)
    center = load_tuning(tuning)
    out: Path = args.out
    if not args.resume and (out / "optuna.journal").exists():
        import optuna
        stored = {s.study_name for s in optuna.get_all_study_summaries(open_storage(out))}
        clash = [k for k in laws if study_name(k) in stored]
        if clash:
            raise FileExistsError(f"{out} already holds a tuning of {clash[0]} (give --resume "
                                  "to continue it, or another --out)")
    if base.get("plant", {}).get("fmu") is None:
        ensure_exo_fmu()  # build once here, not in every worker at the same time
    studies: dict[str, Any] = {}

    def stored_studies() -> dict[str, Any]:
        import optuna
        storage = open_storage(out)
        names = {s.study_name for s in optuna.get_all_study_summaries(storage)}
        return {k: optuna.load_study(study_name=study_name(k), storage=storage)
                for k in KINDS if study_name(k) in names}

    def write_reports(study: Any) -> None:
        everything = stored_studies()
        write_trials_csv(everything, out / "tune.csv")
        write_tuned_toml(everything, center, out / "tuned.toml", budget=args.budget,
                         cases=list(setups[0].cases), actuators=actuators)
        if not args.no_plots:
            for kind, s in everything.items():
                write_convergence_plot(s, kind, out / f"convergence_{kind}.png")

    t0 = time.perf_counter()
    with _common.cluster_client(args) as client:
        for setup in setups:
            n_cases = len(setup.cases)
            t_law = time.perf_counter()
            bar, update = _common.runs_progress(
                setup.n_trials * n_cases, f"tune {setup.kind}", "walk",
                lambda row, cached: f"{row['values'].get('case')} "
                                    f"{'cached' if cached else row['status']}")
            try:
                study = tune_law(client, setup, out, resume=args.resume, on_walk=update,
                                 after_batch=write_reports, retries=args.retries,
                                 retry_failed=args.retry_failed)
            finally:
                if bar is not None:
                    bar.close()
            studies[setup.kind] = study
            write_reports(study)
            best = study.best_trial
            first = min((t for t in study.trials if t.value is not None),
                        key=lambda t: t.number)
            ok = sum(1 for c in best.user_attrs["cases"].values() if c["walk_success"])
            print(f"{setup.kind}: best trial {best.number}, cost {best.value:.4g} rad "
                  f"(default {first.value:.4g}), {ok}/{n_cases} training walks succeeded, "
                  f"{time.perf_counter() - t_law:.0f} s")
    print(f"tuned {', '.join(studies)} in {time.perf_counter() - t0:.0f} s -> "
          f"{out / 'tuned.toml'}")
    return 0

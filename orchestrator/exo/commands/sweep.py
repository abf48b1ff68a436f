"""``exocosim sweep SPEC.toml``: many scenario runs (grid × Monte-Carlo draws) on Dask."""

from __future__ import annotations

import argparse
from pathlib import Path

from orchestrator.exo.commands import _common

__all__ = ["register", "sweep"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` parser."""
    p = subparsers.add_parser(
        "sweep", help="run a parameter sweep / Monte-Carlo study on Dask",
        description="Run every scenario of a sweep spec (grid × random draws), one full "
                    "co-simulation per Dask task, on a local cluster (default) or an "
                    "existing scheduler. Writes DIR/sweep.csv, DIR/runs/<id>/summary.json "
                    "and plots. All runs are validated before the first one starts.")
    p.add_argument("spec", type=Path, metavar="SPEC.toml", help="sweep spec file")
    _common.add_cluster_options(p)
    _common.add_out_option(p, "sweep", "results directory")
    p.add_argument("--resume", action="store_true",
                   help="skip runs whose results are already in DIR (same values; also runs "
                        "that ended crashed or failed)")
    _common.add_retry_failed_option(p)
    p.add_argument("--no-plots", action="store_true", help="write no plots")
    p.add_argument("--dry-run", action="store_true",
                   help="validate every run and list them (id and varied values); run none")
    p.set_defaults(func=sweep)


def sweep(args: argparse.Namespace) -> int:
    """Validate all runs, then run them; 0 when every run produced a summary."""
    from orchestrator.exo.sweep import load_sweep_spec, plan_runs, run_sweep, validate_runs
    from orchestrator.exo.sweep.report import write_sweep_report

    _common.check_counts(args, "workers")
    _common.check_retries(args)
    spec = load_sweep_spec(args.spec)
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    if args.dry_run:
        for t in tasks:
            print(t.run_id, " ".join(f"{p}={v!r}" for p, v in t.values))
        print(f"{len(tasks)} runs valid ({spec.n_grid} grid points × {spec.count} draws)")
        return 0
    bar, update = _common.runs_progress(
        len(tasks), "exocosim sweep", "run",
        lambda row, skipped: f"{row['run_id']} {'resumed' if skipped else row['status']}")
    try:
        with _common.cluster_client(args) as client:
            outcome = run_sweep(client, tasks, args.out, [p for p, _ in tasks[0].values],
                                resume=args.resume, retry_failed=args.retry_failed,
                                retries=args.retries, on_row=update)
    finally:
        if bar is not None:
            bar.close()
    if not args.no_plots:
        write_sweep_report(spec, outcome.rows, args.out)
    bad = outcome.count("failed") + outcome.count("crashed")
    ran = set(outcome.ran)
    retried = sum(1 for r in outcome.rows if r["run_id"] in ran and r.get("attempts", 1) > 1)
    print(f"{len(outcome.rows)} runs ({len(outcome.ran)} run, {len(outcome.skipped)} "
          f"resumed): {len(outcome.rows) - bad} with results, {outcome.count('failed')} "
          f"failed, {outcome.count('crashed')} crashed, {retried} retried after their "
          f"worker died -> {outcome.csv_path}")
    return 0 if bad == 0 else 1

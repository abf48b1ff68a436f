"""``exocosim compare --heldout``: the three laws on the held-out scenarios, on Dask
(:mod:`orchestrator.exo.tuning.heldout`)."""

from __future__ import annotations

import argparse
from pathlib import Path

from controller.kinds import KINDS
from orchestrator.exo.commands import _common

__all__ = ["add_heldout_options", "heldout_compare"]


def add_heldout_options(p: argparse.ArgumentParser) -> None:
    """Options of ``compare --heldout``."""
    p.add_argument("--heldout", action="store_true",
                   help="run the three laws on the held-out scenarios (10 kg payload, forward "
                        "push, 0.15 m stairs, 90 kg wearer; none used by 'exocosim tune') over "
                        "--seeds noise seeds each, on Dask; writes DIR/heldout.md, "
                        "DIR/heldout.json with mean ± std and a paired Wilcoxon test, and the "
                        "figure DIR/heldout.png")
    p.add_argument("--seeds", type=int, default=5, metavar="N",
                   help="noise seeds per held-out scenario (default 5, at least 2)")
    _common.add_cluster_options(p, "--heldout: ")
    p.add_argument("--resume", action="store_true",
                   help="--heldout: keep the walks already finished in DIR")
    _common.add_retry_failed_option(p, "--heldout: ")


def heldout_compare(args: argparse.Namespace) -> int:
    """Validate every walk, run them, write the tables; 0 when every walk has a summary."""
    from orchestrator.cosim.files import write_json
    from orchestrator.exo.scenario import scenario_from_mapping
    from orchestrator.exo.scenario.build import ensure_exo_fmu
    from orchestrator.exo.sweep import run_sweep
    from orchestrator.exo.tuning.heldout import (
        heldout_stats,
        heldout_table,
        heldout_tasks,
        wilcoxon_esmc,
        write_heldout_plot,
    )
    from orchestrator.exo.tuning.scenarios import (
        HELDOUT_SEEDS,
        TRAINING,
        TRAINING_SEED,
        case_documents,
        check_disjoint,
    )
    from orchestrator.exo.tuning.setup import base_of, center_tuning

    if args.seeds < 2:
        raise ValueError(f"--seeds must be >= 2 (a test needs pairs), got {args.seeds}")
    _common.check_counts(args, "workers")
    _common.check_retries(args)
    base, base_dir = base_of(args.config)
    _common.put_overrides(base, (("master", "step", args.step),
                                 ("master", "stop_time", args.stop),
                                 ("plant", "actuators", getattr(args, "actuators", None))))
    tuning = center_tuning(args.tuning, base)
    seeds = list(HELDOUT_SEEDS[:args.seeds]) + [HELDOUT_SEEDS[-1] + k for k in
                                                range(1, args.seeds - len(HELDOUT_SEEDS) + 1)]
    tasks = heldout_tasks(base, base_dir, KINDS, seeds, tuning)
    check_disjoint(list(case_documents(base, TRAINING, TRAINING_SEED).values()),
                   [t.document for t in tasks])
    for t in tasks:  # every walk validates before the first runs
        scenario_from_mapping(t.document, base_dir=Path(base_dir))
    out = Path(args.out) if args.out is not None else Path("results") / "compare-heldout"
    if base.get("plant", {}).get("fmu") is None:
        ensure_exo_fmu()
    bar, update = _common.runs_progress(
        len(tasks), "compare --heldout", "walk",
        lambda row, _: f"{row['values'].get('controller.type')} {row['values'].get('case')} "
                       f"{row['status']}")
    try:
        with _common.cluster_client(args) as client:
            outcome = run_sweep(client, tasks, out / "heldout",
                                ["controller.type", "case", "disturbance.seed",
                                 "controller.tuning"], resume=args.resume,
                                retry_failed=args.retry_failed, retries=args.retries,
                                on_row=update)
    finally:
        if bar is not None:
            bar.close()
    stats = heldout_stats(outcome.rows)
    test = wilcoxon_esmc(outcome.rows)
    label = (args.tuning if args.tuning is not None  # as the user wrote it
             else tuning if tuning is not None else "default")
    write_json(out / "heldout.json", {"tuning": label, "seeds": seeds, "stats": stats,
                                      "wilcoxon": test})
    text = heldout_table(stats, test, label, seeds)
    (out / "heldout.md").write_text(text, encoding="utf-8")
    if not args.no_figures:
        write_heldout_plot(stats, out / "heldout.png", label)
    print(text)
    bad = outcome.count("failed") + outcome.count("crashed")
    print(f"{len(outcome.rows)} held-out walks ({bad} without results) -> {out}")
    return 0 if bad == 0 else 1

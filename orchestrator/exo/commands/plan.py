"""``exocosim plan``: plan a gait, write plan.csv, plan_summary.json and Fig. 7/8/9 PNGs.

Options: ``--config FILE.toml`` (its ``[gait]`` table overrides the terrain's defaults),
``--terrain flat|stairs``, ``--steps N`` (default 4 full steps), ``--optimize`` (run the
seeded differential evolution on ``x_sd, x_ed, y_sd, y_ed`` first), ``--seed``,
``--maxiter``, ``--out DIR`` (default ``plan_out``).
"""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path
from typing import Any

from confcheck import ConfigError

__all__ = ["register", "run"]

DEFAULT_STEPS = 4
"""Full steps of ``exocosim plan`` without ``--steps`` or a config value."""


def register(subparsers: Any) -> None:
    """Add the ``plan`` sub-command."""
    p = subparsers.add_parser("plan", help="plan a ZMP gait (paper §3) and write CSV, JSON, "
                              "figures", description=__doc__.splitlines()[0])
    p.add_argument("--config", type=Path, help="TOML file with a [gait] table")
    p.add_argument("--terrain", choices=("flat", "stairs", "stairs_down"),
                   help="terrain (default flat)")
    p.add_argument("--steps", type=int,
                   help=f"full walking steps on flat ground (default {DEFAULT_STEPS}); "
                        "on stairs the footprints follow the stairs")
    p.add_argument("--optimize", action="store_true",
                   help="optimise x_sd, x_ed, y_sd, y_ed by differential evolution first")
    p.add_argument("--seed", type=int, default=0, help="optimiser seed (default 0)")
    p.add_argument("--maxiter", type=int, default=30, help="optimiser generations (default 30)")
    p.add_argument("--out", type=Path, default=Path("plan_out"), help="output directory")
    p.set_defaults(func=run)


def _file_table(path: Path) -> dict[str, Any]:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(str(path), f"not valid TOML: {exc}") from None
    except RecursionError:
        raise ConfigError(str(path), "not valid TOML: nested too deeply") from None
    table = data.get("gait", {})
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: gait", "must be a table")
    return table


def run(args: argparse.Namespace) -> int:
    """Run the command; returns the exit status."""
    from controller.gait import default_config, plan_gait
    from controller.gait.io import plan_summary, write_plan_csv, write_summary
    from controller.gait.optimize import DEFAULT_BOUNDS, PAPER_OPTIMUM, optimize_gait
    from controller.gait.plots import write_figures

    table = _file_table(args.config) if args.config is not None else {}
    terrain = args.terrain or table.get("terrain", "flat")
    base = default_config(terrain if isinstance(terrain, str) else "flat")
    mapping = {k: getattr(base, k) for k in base.__dataclass_fields__}
    mapping["steps"] = DEFAULT_STEPS
    mapping.update(table)
    if args.terrain is not None:
        mapping["terrain"] = args.terrain
    if args.steps is not None:
        mapping["steps"] = args.steps
    unknown = sorted(set(table) - set(mapping))
    if unknown:
        raise ConfigError(f"gait.{unknown[0]}", f"unknown key (in {args.config})")
    try:
        config = type(base).from_mapping(mapping)
    except ConfigError as exc:
        if args.config is not None and exc.key[5:] in table:
            raise ConfigError(exc.key, f"{exc.message} (in {args.config})") from None
        raise
    extra: dict[str, Any] = {}
    if args.optimize:
        res = optimize_gait(config, seed=args.seed, maxiter=args.maxiter)
        config = res.config
        extra["optimization"] = {
            "method": "scipy.optimize.differential_evolution", "seed": args.seed,
            "maxiter": args.maxiter, "nfev": res.nfev,
            "bounds_m": dict(zip(("x_sd", "x_ed", "y_sd", "y_ed"), DEFAULT_BOUNDS)),
            "optimum_m": res.x, "paper_optimum_m": PAPER_OPTIMUM,
            "J_start_opt_grid": res.J_start, "J_opt_grid": res.J,
            "min_margin_start_m": res.min_margin_start, "min_margin_opt_m": res.min_margin,
        }
    plan = plan_gait(config)
    args.out.mkdir(parents=True, exist_ok=True)
    write_plan_csv(plan, args.out / "plan.csv")
    write_summary(plan_summary(plan, extra), args.out / "plan_summary.json")
    figs = write_figures(plan, args.out)
    print(f"plan: {plan.n_steps} swings, {plan.t[-1]:.2f} s, ZMP inside "
          f"{100 * plan.zmp_in_support_fraction:.1f} % of samples, min margin "
          f"{100 * plan.min_zmp_margin:.2f} cm (double support: {100 * plan.min_ds_margin:.2f} "
          f"cm inside the feet), J = {plan.J:.4g} m² -> {args.out}/ "
          f"(plan.csv, plan_summary.json, {', '.join(f.name for f in figs)})",
          file=sys.stdout)
    return 0

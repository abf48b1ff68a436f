"""``exocosim push-capacity``: the largest pelvis push each law survives, per direction,
load, actuator preset and step-adjustment setting (bisection over the push force)."""

from __future__ import annotations

import argparse
import sys
import tomllib
from pathlib import Path
from typing import Any

from orchestrator.exo.commands import _common

__all__ = ["push_capacity", "register"]

_LAWS = ("pid", "tde-ipid", "tde-ipidesmc")
_PRESETS = ("ideal", "harmonic-drive")
_DIRECTIONS = ("forward", "back", "left", "right")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``push-capacity`` parser."""
    p = subparsers.add_parser(
        "push-capacity", help="largest push impulse survived, per law, direction and load",
        description="For every law x actuator preset x load x step-adjustment setting x "
                    "direction, find the largest impulse [N*s] of a pelvis push (constant "
                    "force for --duration, starting at --push-time, mid single support of "
                    "the default walk) after which the walk still succeeds (walk_success), "
                    "by bisection over the force. Each bisection round's walks run in "
                    "parallel on Dask. Writes DIR/push_capacity.md (table), "
                    "DIR/push_capacity.json, DIR/push_capacity.png (polar plot) and every "
                    "walk under DIR/walks/runs/<id>/.")
    p.add_argument("--config", type=Path, default=None, metavar="FILE.toml",
                   help="base scenario (default: the default walk); the options below "
                        "override its controller type, preset, payload, step adjustment "
                        "and push")
    p.add_argument("--laws", nargs="+", choices=_LAWS, default=list(_LAWS), metavar="LAW",
                   help=f"controller types (default: all: {' '.join(_LAWS)})")
    p.add_argument("--directions", nargs="+", choices=_DIRECTIONS, default=list(_DIRECTIONS),
                   metavar="DIR", help="push directions (default: forward back left right)")
    p.add_argument("--loads", nargs="+", type=float, default=[0.0, 20.0], metavar="KG",
                   help="payload masses [kg] (default: 0 20)")
    p.add_argument("--actuators", nargs="+", choices=_PRESETS, default=None,
                   metavar="PRESET", help="actuator presets (default: the --config "
                                          "scenario's [plant] actuators, else harmonic-drive;"
                                          f" any of {' '.join(_PRESETS)})")
    p.add_argument("--step-adjust", choices=("off", "on", "both"), default="both",
                   help="[stabilizer] step_adjust of the walks (default: both)")
    p.add_argument("--max-impulse", type=float, default=80.0, metavar="NS",
                   help="largest impulse tried [N*s] (default 80)")
    p.add_argument("--tolerance", type=float, default=5.0, metavar="NS",
                   help="width of the final bracket [N*s] (default 5)")
    p.add_argument("--push-time", type=float, default=4.82, metavar="T",
                   help="push start [s] (default 4.82: mid single support)")
    p.add_argument("--duration", type=float, default=0.1, metavar="S",
                   help="push duration [s] (default 0.1)")
    p.add_argument("--resume", action="store_true",
                   help="reuse the walks already in DIR/walks (same values)")
    p.add_argument("--no-plots", action="store_true", help="write no polar plot")
    _common.add_cluster_options(p)
    _common.add_out_option(p, "push_capacity", "results directory")
    p.set_defaults(func=push_capacity)


def _base(path: Path | None) -> tuple[dict[str, Any], str]:
    if path is None:
        return {}, str(Path.cwd())
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"{path}: malformed TOML: {exc}") from None
    return doc, str(path.resolve().parent)


def push_capacity(args: argparse.Namespace) -> int:
    """Run the bisections; 0 when every walk produced a summary."""
    from orchestrator.exo.push import (
        PushSetup,
        cells_of,
        write_polar_figure,
        write_results,
    )
    from orchestrator.exo.push import push_capacity as run_cells

    _common.check_counts(args, "workers")
    _common.check_retries(args)
    if any(m < 0.0 for m in args.loads):
        raise ValueError(f"--loads must be >= 0 kg, got {args.loads}")
    setup = PushSetup(max_impulse=args.max_impulse, tolerance=args.tolerance,
                      push_time=args.push_time, duration=args.duration)
    adjust = {"off": [False], "on": [True], "both": [False, True]}[args.step_adjust]
    base, base_dir = _base(args.config)
    if args.actuators is None:  # the base scenario's preset, else the bench's default
        from orchestrator.exo.scenario.plant_section import DEFAULT_ACTUATORS
        args.actuators = [str(base.get("plant", {}).get("actuators", DEFAULT_ACTUATORS))]
    cells = cells_of(args.laws, args.actuators, args.loads, adjust, args.directions)

    def on_round(n: int, walks: int) -> None:
        print(f"round {n}: {walks} walks", file=sys.stderr, flush=True)

    def on_walk(cell: Any, force: float, walk: dict[str, Any]) -> None:
        verdict = "survived" if walk["walk_success"] else walk["status"] + \
            ("" if walk["fall_time_s"] is None else f" at {walk['fall_time_s']:.2f} s")
        print(f"  {cell.law} {cell.actuators} {cell.load:g} kg steps "
              f"{'on' if cell.step_adjust else 'off'} {cell.direction} "
              f"{walk['impulse_Ns']:.1f} N*s: {verdict}", file=sys.stderr, flush=True)

    with _common.cluster_client(args) as client:
        results = run_cells(client, cells, setup, args.out, base=base, base_dir=base_dir,
                            resume=args.resume, on_walk=on_walk, on_round=on_round)
    paths = write_results(results, setup, args.out)
    if not args.no_plots:
        paths.append(write_polar_figure(results, setup, args.out / "push_capacity.png"))
    print((args.out / "push_capacity.md").read_text(encoding="utf-8"))
    print("wrote " + ", ".join(str(p) for p in paths))
    bad = sum(1 for r in results for w in r.walks if w["status"] in ("failed", "crashed"))
    return 0 if bad == 0 else 1

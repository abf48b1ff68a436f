"""``exocosim compare``: PID, TDE-iPID and TDE-iPIDESMC on the same scenario.

Runs the scenario once per controller (same options as ``exocosim run``) into
``DIR/<controller>/`` and writes ``DIR/comparison.json`` (each run's summary),
``DIR/comparison.md`` (RMS and max error per joint [deg], RMS and peak torque [N·m], steps
walked, fell or not) and the overlaid Figs. 10 and 11 (``compare_tracking.png``,
``compare_torque.png``). Exit status 0 when every run produced results (a fall is a result
to compare, not an error).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

from controller.kinds import KINDS
from orchestrator.exo.commands._heldout import add_heldout_options, heldout_compare
from orchestrator.exo.commands.run import add_scenario_options, scenario_overrides

__all__ = ["compare", "comparison_table", "register"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``compare`` parser."""
    p = subparsers.add_parser(
        "compare", help="run PID, TDE-iPID and TDE-iPIDESMC on the same scenario",
        description="Run the scenario with each controller and write DIR/comparison.json, "
                    "DIR/comparison.md and overlaid tracking/torque figures.")
    add_scenario_options(p)
    add_heldout_options(p)
    p.add_argument("--report", action="store_true",
                   help="also write DIR/report.html, the runs overlaid (as 'exocosim view "
                        "DIR --no-open')")
    p.set_defaults(func=compare)


def _deg(x: float | None) -> str:
    return "–" if x is None or not math.isfinite(x) else f"{math.degrees(x):.2f}"


def _num(x: float | None, fmt: str = ".1f") -> str:
    return "–" if x is None or not math.isfinite(x) else format(x, fmt)


def comparison_table(summaries: dict[str, dict[str, Any]], joints: int = 5) -> str:
    """Markdown tables of the summaries (controller → summary.json content)."""
    lines = ["| controller | status | steps | fell at [s] | " + " | ".join(
        f"RMS e{i} [deg]" for i in range(1, joints + 1)) + " |",
             "|---|---|---|---|" + "---|" * joints]
    for name, s in summaries.items():
        rms = s.get("rms_error_rad") or [None] * joints
        lines.append(f"| {name} | {s.get('status')} | {s.get('steps_completed')} | "
                     f"{_num(s.get('fall_time_s'), '.3f')} | "
                     + " | ".join(_deg(v) for v in rms[:joints]) + " |")
    if any(s.get("tracking_rms_error_rad") for s in summaries.values()):
        lines += ["", "Error against the stabiliser's output (what the controller tracked):",
                  "", "| controller | " + " | ".join(
                      f"RMS e{i} [deg]" for i in range(1, joints + 1)) + " |",
                  "|---|" + "---|" * joints]
        for name, s in summaries.items():
            tr = s.get("tracking_rms_error_rad") or [None] * joints
            lines.append(f"| {name} | " + " | ".join(_deg(v) for v in tr[:joints]) + " |")
    lines += ["", "| controller | " + " | ".join(
        f"max e{i} [deg]" for i in range(1, joints + 1)) + " |", "|---|" + "---|" * joints]
    for name, s in summaries.items():
        mx = s.get("max_error_rad") or [None] * joints
        lines.append(f"| {name} | " + " | ".join(_deg(v) for v in mx[:joints]) + " |")
    lines += ["", "| controller | " + " | ".join(
        f"RMS / peak τ{i} [N·m]" for i in range(1, joints + 1)) + " |",
        "|---|" + "---|" * joints]
    for name, s in summaries.items():
        r = s.get("rms_torque_Nm") or [None] * joints
        pk = s.get("peak_torque_Nm") or [None] * joints
        lines.append(f"| {name} | " + " | ".join(
            f"{_num(a)} / {_num(b)}" for a, b in zip(r[:joints], pk[:joints])) + " |")
    return "\n".join(lines) + "\n"


def compare(args: argparse.Namespace) -> int:
    """Run the three controllers and write the comparison (see the module docstring)."""
    if getattr(args, "heldout", False):
        if getattr(args, "report", False):
            raise ValueError("--report applies to a comparison on one scenario, not to "
                             "--heldout")
        return heldout_compare(args)
    from orchestrator.cosim.files import write_json, write_text
    from orchestrator.exo.plots import plot_torque_overlay, plot_tracking_overlay
    from orchestrator.exo.scenario import load_scenario, run_scenario, write_outputs

    base = scenario_overrides(args)
    out = Path(args.out) if args.out is not None else Path("results") / "compare"
    out.mkdir(parents=True, exist_ok=True)
    summaries: dict[str, dict[str, Any]] = {}
    records = {}
    for kind in KINDS:
        ov = {k: dict(v) for k, v in base.items()}
        ov.setdefault("controller", {})["type"] = kind
        ov.setdefault("output", {})["dir"] = str(out / kind)
        sr = run_scenario(load_scenario(args.config, ov))
        write_outputs(sr)
        summaries[kind] = sr.summary
        records[kind] = sr.result.records
        print(f"{kind}: {sr.summary['status']}, steps {sr.summary.get('steps_completed')}, "
              f"{sr.summary['sim_time_s']:.3f} s")
    write_json(out / "comparison.json", summaries)
    title = (f"# Controller comparison ({summaries[KINDS[-1]].get('terrain')}, "
             f"{summaries[KINDS[-1]].get('base')} base, tuning: "
             f"{base.get('controller', {}).get('tuning') or 'default'})\n\n")
    write_text(out / "comparison.md", title + comparison_table(summaries))
    if not args.no_figures and all(len(r) > 1 for r in records.values()):
        plot_tracking_overlay(records, out / "compare_tracking.png")
        plot_torque_overlay(records, out / "compare_torque.png")
    print(f"comparison -> {out}")
    if getattr(args, "report", False):
        from orchestrator.exo.report import write_report
        print(f"report -> {write_report(out)}")
    return 0

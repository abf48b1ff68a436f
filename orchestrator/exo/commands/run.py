"""``exocosim run``: a scenario (plant FMU + reference + controller + extensions)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from controller.kinds import KINDS
from orchestrator.exo.commands._common import put_overrides

__all__ = ["add_isolation_option", "add_scenario_options", "register", "run",
           "scenario_overrides"]


def add_scenario_options(p: argparse.ArgumentParser) -> None:
    """The scenario options shared by ``run`` (and commands built on it, like ``compare``)."""
    p.add_argument("--config", type=Path, default=None, metavar="FILE.toml",
                   help="scenario file (default: flat ground, floating base, tde-ipidesmc, "
                        "planned gait, h = 1 ms)")
    p.add_argument("--controller", choices=KINDS, default=None,
                   help="joint controller (overrides [controller] type)")
    p.add_argument("--terrain", choices=("flat", "stairs", "stairs_down"), default=None,
                   help="terrain (overrides [plant] terrain)")
    p.add_argument("--base", choices=("floating", "fixed"), default=None,
                   help="floating (walks) or fixed pelvis (overrides [plant] base)")
    p.add_argument("--steps", type=int, default=None, metavar="N",
                   help="number of walking steps (overrides [gait] steps)")
    p.add_argument("--actuators", choices=("ideal", "harmonic-drive"), default=None,
                   help="actuator and sensor preset of the exoskeleton's joints (overrides "
                        "[plant] actuators; default harmonic-drive: geared motors with "
                        "friction, delay, lag and encoders; ideal: exact torque sources "
                        "and sensing, the paper's setting; docs/plant.md)")
    p.add_argument("--step", type=float, default=None, metavar="H",
                   help="communication step [s] (overrides [master] step)")
    p.add_argument("--stop", type=float, default=None, metavar="T",
                   help="stop time [s] (overrides [master] stop_time; default: the "
                        "reference's end)")
    p.add_argument("--out", type=Path, default=None, metavar="DIR",
                   help="output directory (overrides [output] dir, default ./results)")
    p.add_argument("--record", nargs="+", default=None, metavar="VAR",
                   help="comp.var names or patterns to record, e.g. 'plant.q[*]' "
                        "(overrides [output] record; default: every output)")
    p.add_argument("--tuning", default=None, metavar="FILE|common",
                   help="controller tuning file, e.g. DIR/tuned.toml of 'exocosim tune' "
                        "(overrides [controller] tuning; default: the packaged one; "
                        "'common' = its common pole-placement procedure alone, without the "
                        "packaged per-law gains)")
    p.add_argument("--no-figures", action="store_true", help="write no figures")
    add_isolation_option(p)


def add_isolation_option(p: argparse.ArgumentParser) -> None:
    """``--isolate`` / ``--no-isolate`` (shared with ``simulate``)."""
    p.add_argument("--isolate", action=argparse.BooleanOptionalAction, default=None,
                   help="run the plant FMU in a child process, so that a crash, hang or "
                        "runaway allocation ends the run with status error and partial "
                        "results instead of killing exocosim (overrides [plant] isolate; "
                        "default: isolated unless the FMU's modelIdentifier is ExoPlant, "
                        "this project's plant, which runs in process). Not a sandbox: "
                        "see docs/isolation.md")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``run`` parser."""
    p = subparsers.add_parser(
        "run", help="run a scenario: plant FMU + reference + controller",
        description="Run a co-simulation scenario and write DIR/results.csv, "
                    "DIR/summary.json and figures. (Re)builds dist/ExoPlant.fmu if it is "
                    "missing or older than its sources. Exit status 0 only when the run "
                    "completed.")
    add_scenario_options(p)
    p.add_argument("--animate", action="store_true",
                   help="also write the walking animation (GIF), where available")
    p.add_argument("--report", action="store_true",
                   help="also write DIR/report.html (as 'exocosim view DIR --no-open')")
    p.add_argument("--ssp", type=Path, default=None, metavar="FILE.ssp",
                   help="run this SSP 1.0 archive (e.g. from export-ssp) instead of a "
                        "scenario; --step, --stop, --record and --out apply")
    p.add_argument("--algorithm", choices=("gauss-seidel", "jacobi"), default=None,
                   help="coupling order of --ssp (default gauss-seidel)")
    p.set_defaults(func=run)


def scenario_overrides(args: argparse.Namespace) -> dict[str, dict[str, Any]]:
    """The ``{section: {key: value}}`` overrides given on the command line."""
    from orchestrator.exo.scenario.sections import COMMON_TUNING

    tuning = getattr(args, "tuning", None)
    if tuning is not None and tuning != COMMON_TUNING:  # a path here is relative to the cwd
        tuning = str(Path(tuning).expanduser().resolve())
    return put_overrides({}, (
        ("controller", "type", args.controller),
        ("controller", "tuning", tuning),
        ("plant", "terrain", args.terrain),
        ("plant", "base", args.base),
        ("plant", "actuators", getattr(args, "actuators", None)),
        ("gait", "steps", args.steps),
        ("master", "step", args.step),
        ("master", "stop_time", args.stop),
        ("plant", "isolate", getattr(args, "isolate", None)),
        ("output", "dir", str(args.out) if args.out is not None else None),
        ("output", "animate", True if getattr(args, "animate", False) else None),
        ("output", "record", list(args.record) if args.record is not None else None),
        ("output", "figures", False if args.no_figures else None),
    ))


def _progress_bar(total_hint: str) -> tuple[Any, Any]:
    if not sys.stderr.isatty():
        return None, None
    from tqdm import tqdm
    bar = tqdm(total=None, unit="step", desc=total_hint, file=sys.stderr, leave=False)

    def update(done: int, total: int) -> None:
        if bar.total != total:
            bar.total = total
        bar.n = done
        bar.refresh()
    return bar, update


def run(args: argparse.Namespace) -> int:
    """Run the scenario; 0 when completed, else raises after writing what was recorded."""
    from orchestrator.cosim.interrupt import deferred_interrupts
    from orchestrator.exo.commands._common import raise_for_result
    from orchestrator.exo.commands.ssp_run import run_ssp_command
    from orchestrator.exo.scenario import load_scenario, run_scenario, write_outputs

    if getattr(args, "ssp", None) is not None:
        given = [f"--{k}" for k in ("config", "controller", "terrain", "base", "steps")
                 if getattr(args, k) is not None] + (["--animate"] if args.animate else []) \
            + (["--report"] if getattr(args, "report", False) else [])
        if given:
            raise ValueError(f"--ssp runs the archive as it is; {', '.join(given)} do not "
                             "apply (export a new archive instead)")
        return run_ssp_command(args.ssp, args)
    if getattr(args, "algorithm", None) is not None:
        raise ValueError("--algorithm applies to --ssp only (scenarios: [master] algorithm)")
    scenario = load_scenario(args.config, scenario_overrides(args))
    bar, update = _progress_bar("exocosim run")
    with deferred_interrupts() as stop:
        try:
            sr = run_scenario(scenario, progress=update, stop_request=stop)
        finally:
            if bar is not None:
                bar.close()
        out = write_outputs(sr)  # a signal now waits until the files are complete
    s = sr.summary
    print(f"{s['status']}: {s['sim_time_s']:.3f} s simulated in {s['wall_time_s']:.2f} s "
          f"({s['n_comm_steps']} steps) -> {out}")
    if getattr(args, "report", False) and len(sr.result.records) > 1:
        from orchestrator.exo.report import write_report
        print(f"report -> {write_report(out)}")
    if s["status"] == "fallen":
        raise RuntimeError(sr.result.reason)
    raise_for_result(sr.result)
    if stop.requested:  # the signal came while the outputs were being written
        raise KeyboardInterrupt
    return 0

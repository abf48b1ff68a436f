"""``exocosim simulate FMU``: one FMU under our master with constant inputs."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from confcheck import ConfigError
from orchestrator.exo.commands.run import add_isolation_option

__all__ = ["register", "run"]


def _assignment(text: str) -> tuple[str, str]:
    name, eq, value = text.partition("=")
    if not eq or not name.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    return name.strip(), value.strip()


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` parser."""
    p = subparsers.add_parser(
        "simulate", help="simulate any FMI 2.0 co-simulation FMU with constant inputs",
        description="Simulate one FMI 2.0 or 3.0 Co-Simulation FMU under exocosim's master with "
                    "constant inputs; all outputs go to DIR/results.csv, the run's status "
                    "to DIR/summary.json.")
    p.add_argument("fmu", metavar="FMU", help="path of the .fmu file, or of an SSP 1.0 "
                                              "archive (.ssp) to run as it is")
    p.add_argument("--stop", type=float, default=None, metavar="T",
                   help="stop time [s] (default: the FMU's default experiment, else 1 s)")
    p.add_argument("--step", type=float, default=None, metavar="H",
                   help="communication step [s] (default: the FMU's, else stop/500)")
    p.add_argument("--start", type=_assignment, nargs="+", action="extend", default=[],
                   metavar="NAME=VALUE", help="parameter or start value (inputs stay constant)")
    p.add_argument("--record", nargs="+", action="extend", default=None, metavar="VAR",
                   help="variables (names or glob patterns) to record (default: all outputs)")
    p.add_argument("--algorithm", choices=("gauss-seidel", "jacobi"), default="gauss-seidel",
                   help="coupling order (irrelevant for one FMU)")
    p.add_argument("--out", type=Path, default=Path("results"), metavar="DIR",
                   help="output directory (default: ./results)")
    add_isolation_option(p)
    p.add_argument("--step-timeout", type=float, default=60.0, metavar="S",
                   help="isolated: longest FMI call [s] before the FMU's process is killed "
                        "(0 = none; default 60)")
    p.add_argument("--memory-limit-mb", type=float, default=4096.0, metavar="MB",
                   help="isolated: address-space limit of the FMU's process [MiB] "
                        "(0 = none; default 4096)")
    p.add_argument("--cpu-limit-s", type=float, default=0.0, metavar="S",
                   help="isolated: CPU-time limit of the FMU's process [s] (0 = none)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the command; returns 0 on a completed run, raises otherwise (after writing)."""
    from orchestrator.cosim.interrupt import deferred_interrupts
    from orchestrator.cosim.isolated import ChildLimits
    from orchestrator.cosim.single_fmu import simulate_single_fmu
    from orchestrator.exo.commands._common import raise_for_result, write_run_outputs
    from orchestrator.exo.scenario.build import EXO_MODEL_IDENTIFIERS, ISOLATION_KEYS

    for key in ("stop", "step"):
        v = getattr(args, key)
        if v is not None and not math.isfinite(v):
            raise ConfigError(key, f"must be finite, got {v!r}")
    if args.step is not None and args.step <= 0:
        raise ConfigError("step", f"must be > 0 s, got {args.step!r}")
    if str(args.fmu).lower().endswith(".ssp"):
        if args.start:
            raise ConfigError("start", "an SSP archive carries its own parameter sets")
        from orchestrator.exo.commands.ssp_run import run_ssp_command
        return run_ssp_command(Path(args.fmu), args)
    with deferred_interrupts() as stop:
        result = simulate_single_fmu(args.fmu, stop_time=args.stop, step=args.step,
                                     start_values=dict(args.start), record=args.record,
                                     algorithm=args.algorithm, stop_request=stop,
                                     isolate=args.isolate, trusted=EXO_MODEL_IDENTIFIERS,
                                     limits=ChildLimits(memory_mb=args.memory_limit_mb,
                                                        cpu_s=args.cpu_limit_s,
                                                        keys=ISOLATION_KEYS),
                                     step_timeout=args.step_timeout)
        summary = {"status": result.status, "reason": result.reason, "fmu": str(args.fmu),
                   "comm_step_s": result.comm_step,
                   "n_comm_steps": result.n_steps, "sim_time_s": result.end_time,
                   "wall_time_s": result.wall_time}
        write_run_outputs(args.out, result, summary)  # a signal waits for complete files
    raise_for_result(result)
    if stop.requested:  # the signal came while the outputs were being written
        raise KeyboardInterrupt
    return 0

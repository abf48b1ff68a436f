"""Running an SSP archive from ``exocosim run --ssp FILE.ssp`` and ``exocosim simulate FILE.ssp``.

Writes ``DIR/results.csv`` (every output, or ``--record``) and ``DIR/summary.json``. A
component with a Boolean output ``fallen`` (the exoskeleton plant) ends the run when it
becomes true, as in ``exocosim run``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from orchestrator.cosim.interrupt import deferred_interrupts
from orchestrator.cosim.ssp.load import load_ssp
from orchestrator.exo.commands._common import raise_for_result, write_run_outputs

__all__ = ["run_ssp_command"]


def run_ssp_command(path: Path, args: argparse.Namespace) -> int:
    """Run the archive with the command's ``step``, ``stop``, ``algorithm``, ``record``, ``out``."""
    system = load_ssp(path)
    try:
        config = system.master_config(step=args.step, stop_time=args.stop,
                                      algorithm=getattr(args, "algorithm", None)
                                      or "gauss-seidel")
        stops = {f"{c.name}.fallen": "fallen" for c in system.components
                 if getattr(c.variables.get("fallen"), "causality", None) == "output"}
        master = system.master(config, record=args.record, stop_signals=stops)
    except BaseException:
        system.free()
        raise
    out = Path(args.out) if args.out is not None else Path("results")
    with deferred_interrupts() as stop:
        try:
            result = master.run(stop_request=stop)
        finally:
            system.free()
        summary = {"status": result.status, "reason": result.reason, "ssp": str(path),
                   "algorithm": config.algorithm, "comm_step_s": result.comm_step,
                   "n_comm_steps": result.n_steps, "sim_time_s": result.end_time,
                   "wall_time_s": result.wall_time}
        write_run_outputs(out, result, summary)
    print(f"{result.status}: {result.end_time:.3f} s simulated in {result.wall_time:.2f} s "
          f"({result.n_steps} steps) -> {out}")
    if result.status == "stopped":
        raise RuntimeError(result.reason)
    raise_for_result(result)
    if stop.requested:
        raise KeyboardInterrupt
    return 0

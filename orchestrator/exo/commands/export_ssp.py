"""``exocosim export-ssp``: a walking scenario as an SSP 1.0 archive (plant + controller FMU)."""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

from controller.kinds import KINDS
from orchestrator.exo.commands._common import put_overrides

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export-ssp`` parser."""
    p = subparsers.add_parser(
        "export-ssp", help="write a walking scenario as SSP 1.0 (ExoPlant + ExoController)",
        description="Write FILE.ssp: SystemStructure.ssd with the plant and controller FMUs, "
                    "every connection, units, one .ssv parameter set per FMU and the default "
                    "experiment. Runs in exocosim (run --ssp, simulate), libcosim and "
                    "OMSimulator. (Re)builds dist/ExoController.fmu if it is missing or older "
                    "than its sources.")
    p.add_argument("--config", type=Path, default=None, metavar="SCENARIO.toml",
                   help="scenario file (default: the default walk)")
    p.add_argument("--controller", choices=KINDS, default=None,
                   help="joint controller (overrides [controller] type)")
    p.add_argument("--steps", type=int, default=None, metavar="N",
                   help="number of walking steps (overrides [gait] steps)")
    p.add_argument("--stop", type=float, default=None, metavar="T",
                   help="stop time [s] (overrides [master] stop_time)")
    p.add_argument("--fmi", choices=("2", "3"), default="2",
                   help="FMI version of the two FMUs: 2 (ExoPlant, ExoController; default) "
                        "or 3 (ExoPlant3, ExoController3, built if missing); a [plant] fmu "
                        "of the scenario wins")
    p.add_argument("--out", type=Path, required=True, metavar="FILE.ssp",
                   help="the archive to write")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Export; prints the archive's path."""
    from orchestrator.exo.scenario import load_scenario
    from orchestrator.exo.ssp_export import export_ssp

    overrides = put_overrides({}, (("controller", "type", args.controller),
                                   ("gait", "steps", args.steps),
                                   ("master", "stop_time", args.stop)))
    scenario = load_scenario(args.config, overrides)
    if args.fmi == "3" and scenario.plant.fmu is None:
        from orchestrator.exo.scenario.build import ensure_built, exo_fmu_path
        plant3 = ensure_built(exo_fmu_path().with_name("ExoPlant3.fmu"), "plant_fmu.build3")
        scenario = dataclasses.replace(scenario, plant=dataclasses.replace(scenario.plant,
                                                                           fmu=plant3))
    print(export_ssp(scenario, args.out))
    return 0

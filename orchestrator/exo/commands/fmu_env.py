"""``exocosim fmu-env``: print the ``export`` lines a native (C) FMI host needs on this machine
to run the project's FMUs (pythonfmu and pythonfmu3 embed this machine's Python; see
:mod:`orchestrator.cosim.native_env` and docs/fmi3.md, "Native hosts")."""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["register", "run"]


def register(subparsers: Any) -> None:
    """Add the ``fmu-env`` sub-command."""
    p = subparsers.add_parser(
        "fmu-env", help="print the environment a native FMI host needs (LD_PRELOAD, "
        "PYTHONHOME, PYTHONPATH)", description=__doc__.splitlines()[0])
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the three ``export`` lines; 0, or a one-line error without a shared libpython."""
    from orchestrator.cosim.native_env import export_lines, native_host_env

    for line in export_lines(native_host_env()):
        print(line)
    return 0

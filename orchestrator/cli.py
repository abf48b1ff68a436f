"""The ``exocosim`` command line: one sub-command per module in :mod:`orchestrator.exo.commands`.

Each command module defines ``register(subparsers) -> None``, which adds its parser and sets
``func`` (``func(args) -> int``, the exit status) as the parser default. The library never
prints nor reads ``sys.argv``; this module does both.

User mistakes (bad config, missing file, bad FMU …) end with a one-line message on stderr
and a non-zero exit status; ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

__all__ = ["main", "build_parser", "COMMAND_MODULES"]

COMMAND_MODULES: tuple[str, ...] = (
    # each module appends itself here when it lands
    "simulate",
    "run",
    "sweep",
    "compare",
    "optimize_gait",
    "plan",
    "tune",
    "export_ssp",
)

USER_ERRORS: tuple[type[BaseException], ...] = (ValueError, OSError, LookupError,
                                                ArithmeticError, RuntimeError)
"""Exception types reported as one line (our own errors subclass these builtins)."""


def build_parser() -> argparse.ArgumentParser:
    """Return the top-level parser with every registered sub-command."""
    parser = argparse.ArgumentParser(
        prog="exocosim",
        description="FMI co-simulation of a 10-DOF lower-limb exoskeleton "
                    "(DART plant FMU, ZMP gait planner, PID / TDE-iPID / TDE-iPIDESMC).",
    )
    parser.add_argument("--debug", action="store_true",
                        help="show full tracebacks instead of one-line errors")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        importlib.import_module(f"orchestrator.exo.commands.{name}").register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args))
    except KeyboardInterrupt:
        print("exocosim: interrupted", file=sys.stderr)
        return 130
    except USER_ERRORS as exc:
        if args.debug:
            raise
        message = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"exocosim {args.command}: error: {message}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

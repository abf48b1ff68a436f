"""The ``exocosim`` command line: one sub-command per module in :mod:`orchestrator.exo.commands`.

Each command module defines ``register(subparsers) -> None``, which adds its parser and sets
``func`` (``func(args) -> int``, the exit status) as the parser default. The library never
prints nor reads ``sys.argv``; this module does both.

User mistakes (bad config, missing file, bad FMU …) end with a one-line message on stderr
and a non-zero exit status; ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import atexit
import importlib
import os
import sys
import traceback
from collections.abc import Sequence

__all__ = ["COMMAND_MODULES", "build_parser", "exit_now", "main", "run"]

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
    "fmu_env",
    "view",
    "push_capacity",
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


def run() -> None:
    """The ``exocosim`` console script: :func:`main`, then the process ends at once.

    Once every file is written and the streams are flushed, Python's ``atexit`` functions
    run and the process exits with ``os._exit``, without the interpreter's teardown and the
    C exit handlers: in those, pythonfmu 0.7's library destructor reads its static state
    after another exit handler freed it, and depending on the heap a run that succeeded
    aborted ("corrupted double-linked list", exit -6; seen in 1 of 30 processes of a CI run,
    docs/plant.md). ``main`` itself returns normally, for callers in the same process.
    """
    try:
        code = main()
    except SystemExit as exc:  # argparse: --help, --version, usage errors (already printed)
        if isinstance(exc.code, str):
            print(exc.code, file=sys.stderr)
        code = exc.code if isinstance(exc.code, int) else int(exc.code is not None)
    except BaseException:  # noqa: BLE001 - --debug re-raises: show it as Python would
        traceback.print_exc()
        code = 1
    exit_now(code)


def exit_now(code: int) -> None:
    """End the process with ``code`` after the streams are flushed and the ``atexit``
    functions have run, without the interpreter's teardown (see :func:`run`): for any
    process that has loaded the pythonfmu plant FMU and is done."""
    _flush()
    atexit._run_exitfuncs()
    _flush()
    os._exit(code)


def _flush() -> None:
    """Flush stdout and stderr (a closed pipe: nothing left to tell)."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass


if __name__ == "__main__":  # pragma: no cover
    run()

"""Deferred Ctrl-C / SIGTERM: a flag the master checks once per tick.

A signal that raised ``KeyboardInterrupt`` at once would often land inside an FMU's own
Python code (pythonfmu runs the slave in this interpreter), which turns it into
``fmi2Fatal``. Inside :func:`deferred_interrupts` the first SIGINT or SIGTERM only sets
:attr:`StopRequest.requested`; the master ends the run at the next tick with status
``interrupted``. A second signal raises ``KeyboardInterrupt`` immediately.
"""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

__all__ = ["StopRequest", "deferred_interrupts"]


@dataclass
class StopRequest:
    """Set by a signal handler (or by anyone) to ask the master to stop.

    Attributes
    ----------
    requested : bool
        Whether a stop was asked for.
    signal_name : str or None
        ``SIGINT`` / ``SIGTERM`` when a signal asked.
    """

    requested: bool = False
    signal_name: str | None = None


@contextlib.contextmanager
def deferred_interrupts(signals: Sequence[int] = (signal.SIGINT, signal.SIGTERM)
                        ) -> Iterator[StopRequest]:
    """Within the block, the first of ``signals`` sets the returned flag instead of raising.

    Outside the main thread (where handlers cannot be installed) the flag is returned but
    signals keep their default behaviour.
    """
    request = StopRequest()

    def handler(signum: int, frame: object) -> None:
        if request.requested:
            raise KeyboardInterrupt
        request.requested = True
        request.signal_name = signal.Signals(signum).name

    previous = {}
    try:
        for s in signals:
            previous[s] = signal.signal(s, handler)
    except ValueError:  # not the main thread
        for s, h in previous.items():
            signal.signal(s, h)
        previous = {}
    try:
        yield request
    finally:
        for s, h in previous.items():
            signal.signal(s, h)

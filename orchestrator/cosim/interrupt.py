"""Deferred Ctrl-C / SIGTERM: a flag the master checks once per tick.

A signal that raised ``KeyboardInterrupt`` at once would often land inside an FMU's own
Python code (pythonfmu runs the slave in this interpreter), which turns it into
``fmi2Fatal``. Inside :func:`deferred_interrupts` the first SIGINT or SIGTERM only sets
:attr:`StopRequest.requested`; the master ends the run at the next tick with status
``interrupted``. A second signal raises ``KeyboardInterrupt`` immediately.

A tick that never comes (an FMU hung inside a call) would need that second signal; so when
the master is still inside its loop ``ESCALATE_AFTER`` seconds after the first signal, the
signal is sent again to the main thread, once. That ends a call that waits in Python (an
isolated FMU's proxy, a pythonfmu slave); a call hung in native code of an in-process FMU
never returns to Python, and only isolation can end it.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

__all__ = ["ESCALATE_AFTER", "StopRequest", "deferred_interrupts"]

ESCALATE_AFTER = 2.0
"""[s] after the first signal, repeat it if the master has not reached its next tick."""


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
    done = threading.Event()

    def handler(signum: int, frame: object) -> None:
        if request.requested:
            raise KeyboardInterrupt
        request.requested = True
        request.signal_name = signal.Signals(signum).name
        threading.Thread(target=_escalate, args=(signum, done), daemon=True,
                         name="exocosim-escalate").start()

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
        done.set()
        for s, h in previous.items():
            signal.signal(s, h)


def _escalate(signum: int, done: threading.Event) -> None:
    """Repeat ``signum`` to the main thread if, after the grace time, it is still stuck in a
    component call of :meth:`Master.run` (not shutting down, not writing outputs)."""
    if done.wait(ESCALATE_AFTER):
        return
    from orchestrator.cosim.master import Master
    main = threading.main_thread()
    frame = sys._current_frames().get(main.ident or -1)
    codes = set()
    while frame is not None:
        codes.add(frame.f_code)
        frame = frame.f_back
    if Master.run.__code__ in codes and Master._shutdown.__code__ not in codes \
            and not done.is_set() and main.ident is not None:
        signal.pthread_kill(main.ident, signum)

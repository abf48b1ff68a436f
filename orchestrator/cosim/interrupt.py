"""Deferred Ctrl-C / SIGTERM: a flag the master checks once per tick.

A signal that raised ``KeyboardInterrupt`` at once would often land inside an FMU's own
Python code (pythonfmu runs the slave in this interpreter), which turns it into
``fmi2Fatal``. Inside :func:`deferred_interrupts` the first SIGINT or SIGTERM only sets
:attr:`StopRequest.requested`; the master ends the run at the next tick with status
``interrupted``. A second signal raises ``KeyboardInterrupt`` immediately.

A tick that never comes (an FMU hung inside a call) would need that second signal; so when
the master is still inside its loop ``ESCALATE_AFTER`` seconds after the first signal (the
master says so through :meth:`StopRequest.stepping`), the signal is sent again to the main
thread, once. That ends a call that waits in Python (an
isolated FMU's proxy, a pythonfmu slave); a call hung in native code of an in-process FMU
never returns to Python, and only isolation can end it.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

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
    stepping_thread : int or None
        Identifier of the thread whose master is calling its components (starting them and
        stepping), ``None`` outside that part of a run; set by :meth:`stepping`.
    """

    requested: bool = False
    signal_name: str | None = None
    stepping_thread: int | None = field(default=None, compare=False)

    @contextlib.contextmanager
    def stepping(self) -> Iterator[None]:
        """Mark the block (the master's start-up and loop, not its shutdown) as the one in
        which a repeated signal may end a component call that does not return."""
        self.stepping_thread = threading.get_ident()
        try:
            yield
        finally:
            self.stepping_thread = None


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
        threading.Thread(target=_escalate, args=(signum, request, done), daemon=True,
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


def _escalate(signum: int, request: StopRequest, done: threading.Event) -> None:
    """Repeat ``signum`` to the main thread if, after the grace time, its master is still
    in :meth:`StopRequest.stepping` (not shutting down, not writing outputs)."""
    if done.wait(ESCALATE_AFTER):
        return
    main = threading.main_thread().ident
    if main is not None and request.stepping_thread == main and not done.is_set():
        signal.pthread_kill(main, signum)

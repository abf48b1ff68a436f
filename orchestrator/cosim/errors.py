"""Exceptions of the orchestrator; each carries the data that locates the problem.

Configuration problems raise :class:`confcheck.ConfigError`, the project's one configuration
error (imported from :mod:`confcheck`, not from here).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

__all__ = [
    "PROCESS_DIED",
    "ComponentError",
    "ConnectionCheckError",
    "FMIStatusError",
    "FMUProcessError",
    "LogRecord",
    "SimulationError",
]

_STATUS_LABELS = ("OK", "Warning", "Discard", "Error", "Fatal", "Pending")


def status_label(status: int, prefix: str = "fmi2") -> str:
    """Return the FMI name of a status code (``fmi2Error`` …; ``prefix="fmi3"``:
    ``fmi3Error`` …)."""
    if 0 <= status < len(_STATUS_LABELS):
        return prefix + _STATUS_LABELS[status]
    return f"illegal status {status}"


class LogRecord(NamedTuple):
    """One message an FMU logged through the ``fmi2CallbackLogger``."""

    status: int
    """FMI status of the message (0 OK … 4 fatal)."""
    category: str | None
    """Log category (``logStatusError`` …), ``None`` when the FMU passed NULL."""
    message: str
    """The formatted message, stripped."""

    def __str__(self) -> str:
        return f"[{status_label(self.status)}] {self.message}"


class ConnectionCheckError(ValueError):
    """One or more connections or variable names do not match the components.

    All problems found are reported together; the message lists them separated by ``;``
    so that the first line names every problem.

    Attributes
    ----------
    problems : tuple of str
        One sentence per problem (unknown component or variable, wrong causality, type).
    """

    def __init__(self, problems: Sequence[str]) -> None:
        self.problems = tuple(problems)
        n = len(self.problems)
        super().__init__(f"{n} connection problem{'s' if n != 1 else ''}: "
                         + "; ".join(self.problems))


class FMIStatusError(RuntimeError):
    """An FMI function returned a status other than ``fmi2OK``/``fmi2Warning``.

    Attributes
    ----------
    component : str
        Instance name of the FMU in the master.
    function : str
        FMI function name (``fmi2DoStep`` …).
    status : int
        FMI status code (2 discard, 3 error, 4 fatal).
    time : float or None
        Communication time of the call [s]; ``None`` before the experiment starts.
    log : tuple of LogRecord
        The FMU's last log records (most recent last), if it logged any.
    """

    def __init__(self, component: str, function: str, status: int, time: float | None,
                 log: Sequence[LogRecord] = ()) -> None:
        self.component = component
        self.function = function
        self.status = status
        self.time = time
        self.log = tuple(log)
        when = "" if time is None else f" at t = {time:.6f} s"
        # the last two error-level messages: pythonfmu logs the slave's own message (naming
        # the cause), then a generic "Fatal py exception" line
        severe = [r for r in self.log if r.status in (3, 4)][-2:]
        shown = severe or list(self.log[-1:])
        prefix = "fmi3" if function.startswith("fmi3") else "fmi2"
        records = (f"[{status_label(r.status, prefix)}] {r.message}" for r in shown)
        last = (" (FMU log: " + " | ".join(" | ".join(r.split("\n")) for r in records)
                + ")" if shown else "")
        super().__init__(f"{component}: {function} returned {status_label(status, prefix)}"
                         f"{when}{last}")

    def __reduce__(self) -> tuple[type, tuple[object, ...]]:
        """Pickle with the constructor's arguments (errors cross process boundaries)."""
        return (type(self), (self.component, self.function, self.status, self.time, self.log))


class ComponentError(RuntimeError):
    """An in-process component failed or an FMU could not be loaded or instantiated.

    Attributes
    ----------
    component : str
        Component name in the master.
    time : float or None
        Communication time [s] of the failure, ``None`` outside the loop.
    """

    def __init__(self, component: str, message: str, *, time: float | None = None) -> None:
        self.component = component
        self.time = time
        self.message = message
        when = "" if time is None else f" at t = {time:.6f} s"
        super().__init__(f"{component}{when}: {message}")

    def __reduce__(self) -> tuple[object, ...]:
        return (_rebuild, (type(self), dict(vars(self)), str(self)))


def _rebuild(cls: type[BaseException], fields: dict[str, object], text: str) -> BaseException:
    """Unpickle an error whose ``__init__`` takes other arguments than its message."""
    exc = cls.__new__(cls)
    BaseException.__init__(exc, text)
    vars(exc).update(fields)
    return exc


PROCESS_DIED = "the FMU's process "
"""How :attr:`FMUProcessError.cause` starts when the FMU's process died (was killed or
exited), as opposed to a time limit."""


class FMUProcessError(ComponentError):
    """The process that runs an isolated FMU died, or an FMI call exceeded its time limit.

    Attributes
    ----------
    component : str
        Component name in the master.
    function : str
        The FMI call in progress (``fmi2DoStep`` …).
    time : float or None
        Communication time of that call [s].
    cause : str
        What happened: ``killed by SIGSEGV``, ``exited with status 3``,
        ``no answer within step_timeout = 2 s`` …
    """

    def __init__(self, component: str, function: str, time: float | None, cause: str) -> None:
        self.function = function
        self.cause = cause
        when = "" if time is None else f" at t = {time:.6f} s"
        ComponentError.__init__(self, component, f"{function}{when}: {cause}")
        # the one line starts with the component, then the call and the time
        BaseException.__init__(self, f"{component}: {function}{when}: {cause}")

    @property
    def process_died(self) -> bool:
        """True when the FMU's process died (killed by a signal or exited), False when a
        call exceeded its time limit."""
        return self.cause.startswith(PROCESS_DIED)


class SimulationError(RuntimeError):
    """A run stopped on an error; carries the partial result.

    Attributes
    ----------
    result : object
        The :class:`orchestrator.cosim.master.RunResult` recorded up to the failure.
    """

    def __init__(self, message: str, result: object) -> None:
        self.result = result
        super().__init__(message)

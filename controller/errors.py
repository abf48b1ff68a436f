"""Exceptions of the controller package (configuration problems raise
:class:`confcheck.ConfigError`, the project's one configuration error)."""

from __future__ import annotations

__all__ = ["ControllerError", "PlanningError"]


class ControllerError(ArithmeticError):
    """A control law got inputs it cannot use (non-finite, bad shape, time not advancing).

    Attributes
    ----------
    time : float
        Controller time of the call [s].
    joint : int or None
        Paper joint number (1..n), or ``None`` when not joint-specific.
    """

    def __init__(self, message: str, *, time: float, joint: int | None = None) -> None:
        self.time = time
        self.joint = joint
        self.message = message
        where = f" (joint {joint})" if joint is not None else ""
        super().__init__(f"t = {time:.6f} s{where}: {message}")

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (_rebuild, (type(self), self.message, {"time": self.time, "joint": self.joint}))


class PlanningError(ValueError):
    """The gait planner cannot produce the requested gait (e.g. an unreachable ankle target).

    Attributes
    ----------
    time : float or None
        Gait time [s] of the failing sample.
    """

    def __init__(self, message: str, *, time: float | None = None) -> None:
        self.time = time
        self.message = message
        super().__init__(message if time is None else f"t = {time:.4f} s: {message}")

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (_rebuild, (type(self), self.message, {"time": self.time}))


def _rebuild(cls: type, message: str, kwargs: dict) -> Exception:
    """Unpickle an error whose constructor takes keyword-only data."""
    return cls(message, **kwargs)

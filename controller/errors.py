"""Exceptions of the controller package."""

from __future__ import annotations

__all__ = ["ConfigError", "ControllerError", "PlanningError"]


def _one_line(text: str) -> str:
    """Escape line breaks so that an error message stays on one line."""
    return text.replace("\r", "\\r").replace("\n", "\\n")


class ConfigError(ValueError):
    """A configuration value is wrong; the message names the key (and file, if known).

    Attributes
    ----------
    key : str
        Dotted key of the offending entry (``gait.T_d``, ``controller.Kp`` …).
    """

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.message = message
        super().__init__(_one_line(f"{key}: {message}"))

    def __reduce__(self) -> tuple[type, tuple[str, str]]:  # picklable (Dask workers)
        return (type(self), (self.key, self.message))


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

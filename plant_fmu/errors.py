"""Exceptions of the plant package; each carries the data that locates the problem
(:class:`fmukit.errors.DataError`: the constructor's arguments are the data)."""

from __future__ import annotations

from fmukit.errors import DataError

__all__ = ["DivergenceError", "ParameterError", "PlantError"]


class PlantError(RuntimeError):
    """Base class of the plant's run-time errors."""


class ParameterError(DataError, ValueError):
    """A physical or simulation parameter has a bad value.

    Attributes
    ----------
    name : str
        Parameter name as the user spells it (``body_mass``, ``armature[3]`` …).
    value : object
        The offending value.
    reason : str
        What is wrong with it.
    """

    name: str
    value: object
    reason: str
    _fields = ("name", "value", "reason")
    _template = "parameter {name} = {value!r}: {reason}"


class DivergenceError(DataError, PlantError):
    """The DART state became non-finite or exploded.

    Attributes
    ----------
    time : float
        Simulation time of the detection [s].
    joint : int or None
        Paper joint number (1..10) whose state diverged, or ``None`` for the base.
    value : float
        The offending value.
    what : str
        Which quantity diverged (``position``, ``velocity`` …).
    """

    time: float
    joint: int | None
    value: float
    what: str
    _fields = ("time", "joint", "value", "what")

    def _message(self) -> str:
        where = f"joint {self.joint}" if self.joint is not None else "floating base"
        return (f"plant diverged at t = {self.time:.6f} s: {self.what} of {where} = "
                f"{self.value!r}")

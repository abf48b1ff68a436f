"""Exceptions of the plant package; each carries the data that locates the problem."""

from __future__ import annotations

__all__ = ["DivergenceError", "ParameterError", "PlantError"]


class PlantError(RuntimeError):
    """Base class of the plant's run-time errors."""


class ParameterError(ValueError):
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

    def __init__(self, name: str, value: object, reason: str) -> None:
        self.name = name
        self.value = value
        self.reason = reason
        super().__init__(f"parameter {name} = {value!r}: {reason}")

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (type(self), (self.name, self.value, self.reason))


class DivergenceError(PlantError):
    """The DART state became non-finite or exploded.

    Attributes
    ----------
    time : float
        Simulation time of the detection [s].
    joint : int or None
        Paper joint number (1..10) whose state diverged, or ``None`` for the base.
    value : float
        The offending value.
    """

    def __init__(self, time: float, joint: int | None, value: float, what: str) -> None:
        self.time = time
        self.joint = joint
        self.value = value
        self.what = what
        where = f"joint {joint}" if joint is not None else "floating base"
        super().__init__(f"plant diverged at t = {time:.6f} s: {what} of {where} = {value!r}")

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (type(self), (self.time, self.joint, self.value, self.what))

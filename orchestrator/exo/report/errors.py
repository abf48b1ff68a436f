"""Exceptions of the report writer; each carries the data that locates the problem."""

from __future__ import annotations

__all__ = ["ReportError"]


class ReportError(ValueError):
    """A directory cannot be reported on.

    Attributes
    ----------
    path : str
        The directory or file at fault.
    problem : str
        What is wrong with it (``"is not a results directory of run, compare or sweep"`` …).
    """

    def __init__(self, path: str, problem: str) -> None:
        self.path = path
        self.problem = problem
        super().__init__(f"{path}: {problem}")

    def __reduce__(self) -> tuple:  # picklable, like every error of ours
        return (type(self), (self.path, self.problem))

"""The one error of FMU archive checks and extraction."""

from __future__ import annotations

import os
from collections.abc import Sequence

__all__ = ["FMUArchiveError"]


class FMUArchiveError(ValueError):
    """An FMU archive is unsafe or not a usable FMI 2.0 or 3.0 Co-Simulation FMU.

    Attributes
    ----------
    path : str
        The archive (or destination directory) concerned.
    entry : str or None
        The first offending archive entry, ``None`` if the problem is not about one entry.
    problem : str
        What is wrong with it.
    problems : tuple of (str or None, str)
        Every ``(entry, problem)`` found by the same check (the message shows the first).
    """

    def __init__(self, path: str | os.PathLike[str],
                 problems: Sequence[tuple[str | None, str]]) -> None:
        if not problems:
            raise ValueError("FMUArchiveError needs at least one problem")
        self.path = os.fspath(path)
        self.problems = tuple(problems)
        self.entry, self.problem = self.problems[0]
        where = f"entry {self.entry!r}: " if self.entry is not None else ""
        more = len(self.problems) - 1
        tail = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
        super().__init__(f"{self.path}: {where}{self.problem}{tail}")

    def __reduce__(self) -> tuple[type, tuple[str, tuple[tuple[str | None, str], ...]]]:
        """Pickle with the constructor's arguments (errors cross process boundaries)."""
        return (type(self), (self.path, self.problems))

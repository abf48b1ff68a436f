"""The error of a bad SSP archive."""

from __future__ import annotations

import os
from collections.abc import Sequence

__all__ = ["SSPError"]


class SSPError(ValueError):
    """An SSP archive that cannot be run (every problem found by the same check).

    Attributes
    ----------
    path : str
        The ``.ssp`` archive.
    problems : tuple of str
        What is wrong, in document order; the message shows the first and counts the rest.
    """

    def __init__(self, path: str | os.PathLike[str], problems: Sequence[str]) -> None:
        if not problems:
            raise ValueError("SSPError needs at least one problem")
        self.path = os.fspath(path)
        self.problems = tuple(problems)
        more = len(self.problems) - 1
        tail = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
        super().__init__(f"{self.path}: {self.problems[0]}{tail}")

    def __reduce__(self) -> tuple[type, tuple[str, tuple[str, ...]]]:
        """Pickle with the constructor's arguments."""
        return (type(self), (self.path, self.problems))

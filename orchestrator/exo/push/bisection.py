"""Bisection over a push force for the largest one a walk survives (pure, no I/O).

The bracket starts at ``lo = 0`` (the unpushed walk, assumed to survive) and ``hi =
f_max``. The first try is ``f_max``: survived, the capacity is at least ``f_max`` and the
search stops. Otherwise each try halves the bracket (survived: ``lo`` moves up, fell:
``hi`` moves down) until ``hi - lo <= tol``; the capacity is ``lo``. A walk is chaotic, so
survival need not be monotonic in the force: the result is one boundary inside the first
bracket, not the smallest force that ever fails.
"""

from __future__ import annotations

from dataclasses import dataclass, field

__all__ = ["Bisection"]


@dataclass
class Bisection:
    """The search state of one cell.

    Parameters
    ----------
    f_max : float
        Largest force tried [N] (> 0).
    tol : float
        The search stops when the bracket is this narrow [N] (> 0).

    Attributes
    ----------
    lo : float
        Largest force known to survive [N] (0 until one is tried).
    hi : float or None
        Smallest force known to fail [N]; ``None`` before the first try or when ``f_max``
        survived.
    tries : list of (float, bool)
        ``(force [N], survived)`` in the order tried.
    """

    f_max: float
    tol: float
    lo: float = 0.0
    hi: float | None = None
    tries: list[tuple[float, bool]] = field(default_factory=list)

    def __post_init__(self) -> None:
        if not self.f_max > 0.0:
            raise ValueError(f"f_max must be > 0 N, got {self.f_max}")
        if not self.tol > 0.0:
            raise ValueError(f"tol must be > 0 N, got {self.tol}")

    @property
    def done(self) -> bool:
        """No further try is needed."""
        if not self.tries:
            return False
        if self.hi is None:  # f_max survived
            return True
        return self.hi - self.lo <= self.tol

    @property
    def at_least(self) -> bool:
        """``f_max`` survived: the capacity is a lower bound."""
        return bool(self.tries) and self.hi is None

    def next_force(self) -> float | None:
        """The force to try next [N], ``None`` when :attr:`done`."""
        if self.done:
            return None
        if not self.tries:
            return float(self.f_max)
        assert self.hi is not None
        return 0.5 * (self.lo + self.hi)

    def record(self, force: float, survived: bool) -> None:
        """Enter the outcome of a walk pushed with ``force`` [N]."""
        self.tries.append((float(force), bool(survived)))
        if survived:
            self.lo = max(self.lo, float(force))
        elif self.hi is None or force < self.hi:
            self.hi = float(force)

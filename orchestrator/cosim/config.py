"""The time grid and coupling of a run: :class:`MasterConfig`."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from confcheck import ConfigError

__all__ = ["ALGORITHMS", "MasterConfig"]

ALGORITHMS = ("gauss-seidel", "jacobi")
"""The coupling algorithms (see :mod:`orchestrator.cosim.master`)."""


@dataclass(frozen=True, kw_only=True)
class MasterConfig:
    r"""Time grid and coupling of a run.

    Parameters
    ----------
    step : float
        Communication step h [s], > 0.
    stop_time : float
        End of the run [s]; the grid ends at :math:`t_0 + N h`, N = the largest integer with
        :math:`t_0 + N h \le` ``stop_time`` (to 1e-9 relative).
    start_time : float
        :math:`t_0` [s].
    algorithm : {"gauss-seidel", "jacobi"}
        Coupling order (see :mod:`orchestrator.cosim.master`).
    record_every : int
        Record every n-th tick (1 = all) [-].
    event_detection : bool
        End an FMU's step where one of its bound Boolean outputs rises, located by FMU-state
        rollback and bisection (:mod:`orchestrator.cosim.events`); off by default.
    keys : mapping of str to str, optional
        The caller's configuration key of a field, named by :class:`ConfigError`
        (``{"record_every": "output.record_every"}``); a field not in it is
        ``master.<field>``.
    """

    step: float
    stop_time: float
    start_time: float = 0.0
    algorithm: str = "gauss-seidel"
    record_every: int = 1
    event_detection: bool = False
    keys: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        for name in ("step", "stop_time", "start_time"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ConfigError(self._key(name), f"must be a finite number of seconds, "
                                                   f"got {v!r}")
        if self.step <= 0:
            raise ConfigError(self._key("step"), f"must be > 0 s, got {self.step!r}")
        if self.stop_time < self.start_time:
            raise ConfigError(self._key("stop_time"), f"{self.stop_time!r} s is before the "
                                                      f"start time {self.start_time!r} s")
        if self.algorithm not in ALGORITHMS:
            raise ConfigError(self._key("algorithm"), f"{self.algorithm!r} is not one of "
                                                      f"{', '.join(ALGORITHMS)}")
        if (isinstance(self.record_every, bool) or not isinstance(self.record_every, int)
                or self.record_every < 1):
            raise ConfigError(self._key("record_every"),
                              f"must be an integer >= 1, got {self.record_every!r}")
        if not isinstance(self.event_detection, bool):
            raise ConfigError(self._key("event_detection"),
                              f"must be true or false, got {self.event_detection!r}")

    def _key(self, name: str) -> str:
        return self.keys.get(name, f"master.{name}")

    @property
    def n_steps(self) -> int:
        """Number of communication steps N [-]."""
        span = (self.stop_time - self.start_time) / self.step
        return math.floor(span * (1 + 1e-9) + 1e-9)

    def time(self, k: int) -> float:
        """Communication point :math:`t_k = t_0 + k h` [s]."""
        return self.start_time + k * self.step

"""Monte-Carlo distributions of the ``[random]`` table of a sweep spec.

Each varied quantity gets its own random stream, seeded from the spec's ``seed`` and a CRC
of its dotted path, so adding a quantity does not change the draws of the others and the
draws are the same on every platform (numpy's PCG64).

Forms (TOML inline tables)
--------------------------
``{ uniform = [low, high] }``
    Continuous uniform on ``[low, high)``, ``low < high``.
``{ normal = [mean, std] }``, optional ``min``, ``max``
    Gaussian, ``std > 0``, clipped to ``[min, max]`` when given (``min < max``).
``{ integers = [low, high] }``
    Whole numbers uniform on ``low..high`` inclusive, ``low <= high``.
``{ choice = [a, b, …] }``
    One of the listed values (non-empty), equally likely.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from confcheck import ConfigError
from confcheck.checks import number, shown

__all__ = ["KINDS", "Distribution", "draw_column", "is_distribution", "parse_distribution"]

KINDS: tuple[str, ...] = ("uniform", "normal", "integers", "choice")
_MAX_INT = 2 ** 62  # numpy's integer draws are int64
_OPTIONAL = ("min", "max")


def is_distribution(value: Any) -> bool:
    """Whether a TOML table is a distribution (has exactly one key of :data:`KINDS`)."""
    return isinstance(value, Mapping) and len(set(value) & set(KINDS)) == 1


@dataclass(frozen=True, kw_only=True)
class Distribution:
    """One validated distribution.

    Parameters
    ----------
    path : str
        Dotted scenario path it varies (used in messages and for the stream seed).
    kind : str
        One of :data:`KINDS`.
    args : tuple
        ``(low, high)``, ``(mean, std)`` or the choices.
    low, high : float or None
        Clipping bounds of ``normal`` (``None`` = unbounded).
    """

    path: str
    kind: str
    args: tuple[Any, ...]
    low: float | None = None
    high: float | None = None

    def __post_init__(self) -> None:
        key = f"random.{self.path}"
        if self.kind not in KINDS:
            raise ConfigError(key, f"unknown distribution {self.kind!r} (known: "
                                   f"{', '.join(KINDS)})")
        if self.kind == "choice":
            if len(self.args) == 0:
                raise ConfigError(key, "choice needs at least one value")
            return
        if len(self.args) != 2:
            raise ConfigError(key, f"{self.kind} takes 2 numbers, got {shown(list(self.args))}")
        a, b = (float(number(key, x)) for x in self.args)
        if self.kind == "uniform" and not a < b:
            raise ConfigError(key, f"uniform bounds need low < high, got [{a:g}, {b:g}]")
        if self.kind == "integers" and (a != int(a) or b != int(b) or not a <= b):
            raise ConfigError(key, f"integers bounds need whole low <= high, got "
                                       f"[{a:g}, {b:g}]")
        if self.kind == "integers" and max(abs(a), abs(b)) > _MAX_INT:
            raise ConfigError(key, f"integers bounds must lie within ±2**62, got "
                                   f"[{a:g}, {b:g}]")
        if self.kind == "normal":
            if not b > 0.0:
                raise ConfigError(key, f"normal std must be > 0, got {b:g}")
            lo = number(f"{key}.min", self.low, allow_none=True)
            hi = number(f"{key}.max", self.high, allow_none=True)
            if lo is not None and hi is not None and not lo < hi:
                raise ConfigError(key, f"normal clip needs min < max, got [{lo:g}, {hi:g}]")
        elif self.low is not None or self.high is not None:
            raise ConfigError(key, "min/max apply to normal only")

    def draw(self, rng: np.random.Generator, count: int) -> list[Any]:
        """``count`` draws from ``rng`` as plain Python values (float, int or a choice)."""
        if self.kind == "uniform":
            return [float(x) for x in rng.uniform(self.args[0], self.args[1], count)]
        if self.kind == "integers":
            return [int(x) for x in rng.integers(int(self.args[0]), int(self.args[1]),
                                                 count, endpoint=True)]
        if self.kind == "normal":
            x = rng.normal(self.args[0], self.args[1], count)
            x = np.clip(x, -np.inf if self.low is None else self.low,
                        np.inf if self.high is None else self.high)
            return [float(v) for v in x]
        idx = rng.integers(0, len(self.args), count)
        return [self.args[int(i)] for i in idx]


def parse_distribution(path: str, table: Mapping[str, Any]) -> Distribution:
    """Build a :class:`Distribution` from its TOML table (see the module docstring).

    Raises
    ------
    ConfigError
        Unknown keys, a missing or unknown kind, bad bounds (key ``random.<path>``).
    """
    key = f"random.{path}"
    if not isinstance(table, Mapping):
        raise ConfigError(key, f"must be a distribution table like {{ uniform = [0, 1] }}, "
                               f"got {shown(table)}")
    kinds = [k for k in table if k in KINDS]
    unknown = sorted(set(table) - set(KINDS) - set(_OPTIONAL))
    if unknown or len(kinds) != 1:
        raise ConfigError(key, f"needs exactly one of {', '.join(KINDS)} (optional min/max "
                               f"for normal), got keys {sorted(table)!r}")
    args = table[kinds[0]]
    if not isinstance(args, Sequence) or isinstance(args, str):
        raise ConfigError(key, f"{kinds[0]} takes a list, got {shown(args)}")
    return Distribution(path=path, kind=kinds[0], args=tuple(args), low=table.get("min"),
                        high=table.get("max"))


def draw_column(dist: Distribution, seed: int, count: int) -> list[Any]:
    """The ``count`` draws of ``dist`` for spec seed ``seed`` (independent of other paths)."""
    rng = np.random.default_rng([seed, zlib.crc32(dist.path.encode("utf-8"))])
    return dist.draw(rng, count)

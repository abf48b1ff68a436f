"""Validation helpers of the scenario loader; each raises ConfigError naming the key."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from orchestrator.cosim.errors import ConfigError

__all__ = [
    "boolean",
    "choice",
    "integer",
    "number",
    "reject_unknown",
    "string",
    "string_list",
    "table",
    "vector",
]


def number(key: str, value: Any, *, lower: float | None = None, strict: bool = False,
           allow_none: bool = False) -> float | None:
    """A finite real number, optionally ``> lower`` (``strict``) or ``>= lower``."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(key, f"must be a number, got {value!r}")
    try:
        v = float(value)
    except OverflowError:
        raise ConfigError(key, f"must be finite, got {value!r}") from None
    if not math.isfinite(v):
        raise ConfigError(key, f"must be finite, got {value!r}")
    if lower is not None and (v <= lower if strict else v < lower):
        raise ConfigError(key, f"must be {'>' if strict else '>='} {lower:g}, got {value!r}")
    return v


def integer(key: str, value: Any, *, lower: int | None = None,
            upper: int | None = None) -> int:
    """A whole number (``lower <= value <= upper``)."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(key, f"must be a whole number, got {value!r}")
    if lower is not None and value < lower:
        raise ConfigError(key, f"must be >= {lower}, got {value!r}")
    if upper is not None and value > upper:
        raise ConfigError(key, f"must be <= {upper}, got {value!r}")
    return int(value)


def boolean(key: str, value: Any) -> bool:
    """``true`` or ``false``."""
    if not isinstance(value, bool):
        raise ConfigError(key, f"must be true or false, got {value!r}")
    return value


def string(key: str, value: Any) -> str:
    """A non-empty string."""
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(key, f"must be a non-empty string, got {value!r}")
    return value


def choice(key: str, value: Any, options: Sequence[str]) -> str:
    """One of ``options``."""
    if value not in options:
        raise ConfigError(key, f"must be one of {', '.join(options)}, got {value!r}")
    return str(value)


def table(key: str, value: Any) -> Mapping[str, Any]:
    """A TOML table (mapping)."""
    if not isinstance(value, Mapping):
        raise ConfigError(key, f"must be a table, got {type(value).__name__}")
    return value


def string_list(key: str, value: Any, *, allow_none: bool = True) -> tuple[str, ...] | None:
    """A list of strings."""
    if value is None and allow_none:
        return None
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise ConfigError(key, f"must be a list of strings, got {value!r}")
    for i, v in enumerate(value):
        if not isinstance(v, str):
            raise ConfigError(f"{key}[{i}]", f"must be a string, got {v!r}")
    return tuple(value)


def vector(key: str, value: Any, n: int) -> tuple[float, ...]:
    """A list of ``n`` finite numbers."""
    if isinstance(value, str) or not isinstance(value, Sequence) or len(value) != n:
        raise ConfigError(key, f"must be a list of {n} numbers, got {value!r}")
    return tuple(number(f"{key}[{i + 1}]", v) for i, v in enumerate(value))  # type: ignore


def reject_unknown(where: str, mapping: Mapping[str, Any], known: Sequence[str]) -> None:
    """Raise for the first key not in ``known`` (sorted, so the error is deterministic)."""
    unknown = sorted(set(mapping) - set(known))
    if unknown:
        raise ConfigError(f"{where}.{unknown[0]}",
                          f"unknown key (known: {', '.join(sorted(known))})")

"""Typed readers of configuration values; each returns the value or raises ConfigError.

Every reader takes the dotted ``key`` of the entry first (``gait.T_d``,
``controller.Kp``) and raises :class:`~confcheck.ConfigError` naming it; list
entries are named ``key[i]`` with ``i`` counted from 1 (the paper's joint numbers). The
messages show the bad value with a bounded ``repr`` (:func:`shown`), so an error stays
one short line whatever it was given.

Readers accept what TOML produces (``bool``, ``int``, ``float``, ``str``, lists, tables)
and numpy scalars where numbers are asked for; ``bool`` is never a number.
"""

from __future__ import annotations

import math
import numbers
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import fields
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from confcheck.errors import ConfigError

__all__ = [
    "boolean",
    "choice",
    "from_table",
    "integer",
    "joint_tuple",
    "number",
    "path",
    "per_joint",
    "read_toml",
    "reject_unknown",
    "shown",
    "string",
    "string_list",
    "table",
    "vector",
]

_T = TypeVar("_T")
_SHOWN = 40
"""Longest ``repr`` of a bad value in a message [characters]."""


def shown(value: Any) -> str:
    """A bounded ``repr`` of ``value`` for an error message (at most 40 characters)."""
    text = repr(value)
    return text if len(text) <= _SHOWN else text[:_SHOWN - 3] + "..."


def _bounds(lower: float | None, upper: float | None, strict: bool) -> str:
    parts = []
    if lower is not None:
        parts.append(f"{'>' if strict else '>='} {lower:g}")
    if upper is not None:
        parts.append(f"<= {upper:g}")
    return " and ".join(parts)


def _real(key: str, value: Any) -> float:
    """A real number (not a bool) as a float; an int beyond the float range is refused."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(key, f"must be a number, got {shown(value)}")
    try:
        return float(value)
    except OverflowError:
        raise ConfigError(key, f"must be finite, got {shown(value)}") from None


def number(key: str, value: Any, *, lower: float | None = None, upper: float | None = None,
           strict: bool = False, allow_none: bool = False,
           allow_inf: bool = False) -> float | None:
    """A finite real number as a float, ``>= lower`` (``> lower`` when ``strict``) and
    ``<= upper``.

    ``allow_none`` lets ``None`` through (an optional value); ``allow_inf`` accepts ``+inf``
    (an unlimited bound).
    """
    if value is None and allow_none:
        return None
    v = _real(key, value)
    if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0.0)):
        raise ConfigError(key, f"must be finite, got {shown(value)}")
    if (lower is not None and (v <= lower if strict else v < lower)) or \
            (upper is not None and v > upper):
        raise ConfigError(key, f"must be {_bounds(lower, upper, strict)}, got {shown(value)}")
    return v


def integer(key: str, value: Any, *, lower: int | None = None,
            upper: int | None = None) -> int:
    """A whole number (not a bool, not a float), ``lower <= value <= upper``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ConfigError(key, f"must be a whole number, got {shown(value)}")
    v = int(value)
    if (lower is not None and v < lower) or (upper is not None and v > upper):
        raise ConfigError(key, f"must be a whole number {_bounds(lower, upper, False)}, "
                               f"got {shown(value)}")
    return v


def boolean(key: str, value: Any) -> bool:
    """``true`` or ``false``."""
    if not isinstance(value, bool):
        raise ConfigError(key, f"must be true or false, got {shown(value)}")
    return value


def string(key: str, value: Any) -> str:
    """A string that is not empty or blank."""
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(key, f"must be a non-empty string, got {shown(value)}")
    return value


def choice(key: str, value: Any, options: Sequence[str]) -> str:
    """One of the strings ``options``."""
    if not isinstance(value, str) or value not in options:
        raise ConfigError(key, f"must be one of {', '.join(options)}, got {shown(value)}")
    return value


def table(key: str, value: Any) -> Mapping[str, Any]:
    """A TOML table (any mapping)."""
    if not isinstance(value, Mapping):
        raise ConfigError(key, f"must be a table, got {type(value).__name__}")
    return value


def _is_list(value: Any) -> bool:
    """A list, tuple or 1-D array (not a string)."""
    if isinstance(value, np.ndarray):
        return value.ndim == 1
    return isinstance(value, Sequence) and not isinstance(value, (str, bytes))


def string_list(key: str, value: Any, *, allow_none: bool = False) -> tuple[str, ...] | None:
    """A list of strings (``None`` too when ``allow_none``)."""
    if value is None and allow_none:
        return None
    if not _is_list(value):
        raise ConfigError(key, f"must be a list of strings, got {shown(value)}")
    for i, v in enumerate(value, start=1):
        if not isinstance(v, str):
            raise ConfigError(f"{key}[{i}]", f"must be a string, got {shown(v)}")
    return tuple(value)


def vector(key: str, value: Any, n: int) -> tuple[float, ...]:
    """A list of exactly ``n`` finite numbers."""
    if not _is_list(value) or len(value) != n:
        raise ConfigError(key, f"must be a list of {n} numbers, got {shown(value)}")
    return tuple(number(f"{key}[{i}]", v) for i, v in enumerate(value, start=1))  # type: ignore[misc]


def joint_tuple(key: str, value: Any, n: int | None, *, lower: float | None = None,
                strict: bool = False, allow_inf: bool = False) -> tuple[float, ...]:
    """One finite number per joint, as a tuple of floats (entries ``key[j]``, j = 1..n).

    ``n`` is the expected number of joints (``None``: any number >= 1); ``lower``,
    ``strict`` and ``allow_inf`` apply to every entry as in :func:`number`.
    """
    if not _is_list(value):
        raise ConfigError(key, f"must be a sequence of numbers, got {shown(value)}")
    out = tuple(number(f"{key}[{j}]", v, lower=lower, strict=strict, allow_inf=allow_inf)
                for j, v in enumerate(value, start=1))
    if not out:
        raise ConfigError(key, "needs at least one joint")
    if n is not None and len(out) != n:
        raise ConfigError(key, f"must have {n} entries (one per joint), has {len(out)}")
    return out  # type: ignore[return-value]


def per_joint(key: str, value: Any, n: int) -> NDArray[np.float64]:
    """A scalar for every joint or a list of ``n`` numbers, as an ``(n,)`` float array.

    Entries are only type-checked (``inf`` and ``nan`` pass): the configuration the values
    end up in checks their ranges.
    """
    if isinstance(value, numbers.Real) and not isinstance(value, bool):
        return np.full(n, _real(key, value))
    if not _is_list(value):
        raise ConfigError(key, f"must be a number or a list of numbers, got {shown(value)}")
    if len(value) != n:
        raise ConfigError(key, f"must be a scalar or have {n} entries (one per joint), "
                               f"has {len(value)}")
    return np.array([_real(f"{key}[{j}]", v) for j, v in enumerate(value, start=1)],
                    dtype=float).reshape(n)


def path(key: str, value: Any, base: Path | None = None) -> Path:
    """A file name with ``~`` expanded; a relative one is taken relative to ``base``
    (unchanged when ``base`` is ``None``)."""
    text = string(key, value)
    try:
        p = Path(text).expanduser()
    except RuntimeError:  # "~user" without such a user
        raise ConfigError(key, f"cannot expand the home directory in {shown(text)}") from None
    return p if base is None or p.is_absolute() else base / p


def _printable(name: Any) -> str:
    """``str(name)`` with its unprintable characters escaped (``\\n`` …)."""
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii")
                   for c in str(name))


def reject_unknown(where: str, mapping: Mapping[Any, Any], known: Iterable[str], *,
                   what: str = "key", escape: bool = False) -> None:
    """Raise for the first entry of ``mapping`` not in ``known`` (in sorted order, so the
    error is the same every time), naming ``where.<entry>`` (``<entry>`` for
    ``where = ""``).

    The error's text is always one line; ``escape`` also escapes unprintable characters of
    the entry's name in the error's ``key`` itself.
    """
    names = sorted(known)
    unknown = sorted((k for k in mapping if k not in names), key=str)
    if unknown:
        leaf = _printable(unknown[0]) if escape else str(unknown[0])
        raise ConfigError(f"{where}.{leaf}" if where else leaf,
                          f"unknown {what} (known: {', '.join(names)})")


def from_table(cls: type[_T], value: Any, key: str, *, escape: bool = False) -> _T:
    """Build the keyword-only dataclass ``cls`` from the table ``value`` whose entries are
    its field names (an unknown entry raises naming ``key.<entry>``, ``escape`` as in
    :func:`reject_unknown`); the dataclass validates the values itself."""
    t = table(key, value)
    reject_unknown(key, t, [f.name for f in fields(cls) if f.init],  # type: ignore[arg-type]
                   escape=escape)
    return cls(**t)


def read_toml(path: Path, key: str, what: str) -> dict[str, Any]:
    """Read a TOML configuration file.

    Parameters
    ----------
    path : pathlib.Path
        The file; named as the error's ``source``.
    key : str
        The key of the errors about the file as a whole (``scenario``, ``spec``).
    what : str
        What the file is, for the missing-file message (``scenario file``, ``sweep spec``).

    Raises
    ------
    FileNotFoundError
        ``path`` does not exist.
    ConfigError
        Not UTF-8 text, or malformed (or too deeply nested) TOML.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"{what} {str(path)!r} does not exist") from None
    except UnicodeDecodeError:
        raise ConfigError(key, "not a UTF-8 text file", source=path) from None
    try:
        return tomllib.loads(text)
    except (tomllib.TOMLDecodeError, RecursionError) as exc:
        why = exc if isinstance(exc, tomllib.TOMLDecodeError) else "nested too deeply"
        raise ConfigError(key, f"malformed TOML: {why}", source=path) from None

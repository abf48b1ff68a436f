"""Comparing large outputs (results.csv …) in a test: a failure is one short line, at once.

A bare ``assert a == b`` on two multi-megabyte strings makes pytest's assertion rewriting
diff them with difflib, which can run for tens of minutes. These helpers compare hashes
first and, on a difference, report the first differing line only.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence

__all__ = ["assert_same_text", "assert_text_prefix"]

_SHOWN = 160  # [characters] of a differing line shown in the message


def _lines(x: bytes | str | Sequence[str]) -> list[str]:
    if isinstance(x, bytes):
        x = x.decode("utf-8", errors="replace")
    return x.splitlines() if isinstance(x, str) else list(x)


def _first_difference(a: list[str], b: list[str]) -> str:
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return f"line {i + 1} differs: {x[:_SHOWN]!r} != {y[:_SHOWN]!r}"
    return f"{len(a)} lines != {len(b)} lines (one is a prefix of the other)"


def assert_same_text(a: bytes | str, b: bytes | str, what: str = "outputs") -> None:
    """``a`` and ``b`` are identical (sha256); otherwise fail naming the first differing
    line of ``what``."""
    ha = hashlib.sha256(a if isinstance(a, bytes) else a.encode()).hexdigest()
    hb = hashlib.sha256(b if isinstance(b, bytes) else b.encode()).hexdigest()
    if ha != hb:
        msg = f"{what} differ: {_first_difference(_lines(a), _lines(b))}"
        raise AssertionError(msg)


def assert_text_prefix(part: bytes | str | Sequence[str], full: bytes | str | Sequence[str],
                       what: str = "output") -> None:
    """Every line of ``part`` equals the line of ``full`` at the same place (``part`` is
    a prefix of ``full``, line by line); otherwise fail naming the first differing line."""
    p, f = _lines(part), _lines(full)
    if len(p) > len(f) or p != f[:len(p)]:
        raise AssertionError(f"{what} is not a prefix: {_first_difference(p, f)}")

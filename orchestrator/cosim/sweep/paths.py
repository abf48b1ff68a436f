"""Dotted paths into a scenario TOML document (``plant.parameters.payload_mass`` …)."""

from __future__ import annotations

import copy
from collections.abc import Iterator, Mapping
from typing import Any

__all__ = ["deep_copy", "flatten_leaves", "get_path", "set_path", "split_path"]


def split_path(path: str) -> tuple[str, ...]:
    """Split ``"a.b.c"`` into ``("a", "b", "c")``; every part must be non-empty.

    Raises
    ------
    ValueError
        An empty part (``"a..b"``, a leading or trailing dot).
    """
    parts = tuple(path.split("."))
    if len(parts) < 2 or any(not p.strip() for p in parts):
        raise ValueError(f"{path!r} is not a dotted path 'section.key[.key…]'")
    return parts


def set_path(data: dict[str, Any], path: str, value: Any) -> None:
    """Set ``value`` at ``path`` in the nested dict ``data``, creating tables on the way.

    Raises
    ------
    ValueError
        A part of the path already holds a value that is not a table.
    """
    parts = split_path(path)
    node = data
    for i, part in enumerate(parts[:-1]):
        child = node.get(part)
        if child is None:
            child = node[part] = {}
        elif not isinstance(child, dict):
            raise ValueError(f"{'.'.join(parts[:i + 1])!r} is a value, not a table, so "
                             f"{path!r} cannot be set")
        node = child
    node[parts[-1]] = value


def get_path(data: Mapping[str, Any], path: str, default: Any = None) -> Any:
    """The value at ``path`` in ``data`` (``default`` when any part is missing)."""
    node: Any = data
    for part in split_path(path):
        if not isinstance(node, Mapping) or part not in node:
            return default
        node = node[part]
    return node


def flatten_leaves(table: Mapping[str, Any], is_leaf: Any,
                   prefix: str = "") -> Iterator[tuple[str, Any]]:
    """Yield ``(dotted path, value)`` for a TOML table written either with quoted dotted keys
    (``"plant.parameters.m" = 1``) or as nested tables; ``is_leaf(value)`` says when a nested
    table is itself a value (e.g. ``{start, stop, num}``)."""
    for key, value in table.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping) and not is_leaf(value):
            yield from flatten_leaves(value, is_leaf, prefix=f"{path}.")
        else:
            yield path, value


def deep_copy(data: Mapping[str, Any]) -> dict[str, Any]:
    """A deep, plain-dict copy of a TOML document."""
    return copy.deepcopy({k: (dict(v) if isinstance(v, Mapping) else v)
                          for k, v in data.items()})

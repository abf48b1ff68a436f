"""A small TOML writer for scenario documents (tables, scalars, arrays), checked by
reading its own output back with :mod:`tomllib`."""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Mapping
from typing import Any

__all__ = ["dumps_toml"]

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k, ensure_ascii=False)


def _value(v: Any, where: str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    if isinstance(v, Mapping):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x, where)}" for k, x in v.items()) + " }"
    raise ValueError(f"{where}: cannot write {type(v).__name__} value {v!r} as TOML")


def _table(doc: Mapping[str, Any], prefix: tuple[str, ...], out: list[str]) -> None:
    scalars = [(k, v) for k, v in doc.items() if not isinstance(v, Mapping)]
    tables = [(k, v) for k, v in doc.items() if isinstance(v, Mapping)]
    if prefix and (scalars or not tables):
        out.append("[" + ".".join(_key(p) for p in prefix) + "]")
    for k, v in scalars:
        out.append(f"{_key(k)} = {_value(v, '.'.join(prefix + (k,)))}")
    if scalars or prefix:
        out.append("")
    for k, v in tables:
        _table(v, prefix + (k,), out)


def dumps_toml(doc: Mapping[str, Any]) -> str:
    """The TOML text of a document of nested tables, scalars and arrays.

    Raises
    ------
    ValueError
        A value TOML cannot hold (``None``, objects), or the text does not read back equal.
    """
    out: list[str] = []
    _table(doc, (), out)
    text = "\n".join(out).rstrip() + "\n"
    if _normalise(tomllib.loads(text)) != _normalise(doc):
        raise ValueError("TOML writer: the document does not read back equal")
    return text


def _normalise(x: Any) -> Any:
    if isinstance(x, Mapping):
        return {k: _normalise(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_normalise(v) for v in x]
    if isinstance(x, float) and math.isnan(x):
        return "nan"
    return x

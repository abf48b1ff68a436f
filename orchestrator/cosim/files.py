"""Result files: one atomic writer, and the JSON and TOML forms written through it.

Every file is written to ``<path>.part`` first, which then replaces ``path``
(:func:`os.replace`): a reader, a resumed sweep or an interrupted run never sees a
truncated file under the final name; on failure the ``.part`` file is removed. There is no
``fsync``: the guarantee is against interrupted writes, not power loss.

JSON is strict (RFC 8259): :func:`json_safe` turns numpy values into Python ones, tuples
into lists, keys into strings and non-finite floats into ``null``. TOML goes through
``tomli-w``.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

import tomli_w

__all__ = ["atomic_open", "json_safe", "write_json", "write_text", "write_toml"]


@contextmanager
def atomic_open(path: str | os.PathLike[str], *, newline: str | None = None,
                binary: bool = False) -> Iterator[IO[Any]]:
    """Open ``<path>.part`` for writing UTF-8 text (or bytes); on a clean exit it replaces
    ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The final file; its directory must exist.
    newline : str, optional
        As for :func:`open` (``""`` for :mod:`csv` writers); text only.
    binary : bool
        Open for bytes instead of text.
    """
    path = Path(path)
    part = path.with_name(path.name + ".part")
    try:
        with (open(part, "wb") if binary
              else open(part, "w", encoding="utf-8", newline=newline)) as fh:
            yield fh
        os.replace(part, path)
    finally:
        part.unlink(missing_ok=True)


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically; returns the path."""
    with atomic_open(path) as fh:
        fh.write(text)
    return Path(path)


def json_safe(x: Any) -> Any:
    """``x`` as strict-JSON data: numpy values → Python, tuples → lists, keys → str,
    NaN and ±inf → ``None``."""
    if hasattr(x, "tolist") and not isinstance(x, (str, bytes)):
        x = x.tolist()  # numpy scalars and arrays
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {str(k): json_safe(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [json_safe(v) for v in x]
    return x


def write_json(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``json_safe(data)`` as indented strict JSON with a final newline, atomically."""
    return write_text(path, json.dumps(json_safe(data), indent=2, allow_nan=False) + "\n")


def write_toml(path: str | os.PathLike[str], doc: Mapping[str, Any], *,
               header: str = "") -> Path:
    """Write a document of tables, scalars and arrays as TOML (``tomli-w``), atomically.

    Parameters
    ----------
    header : str
        Comment lines put before the document (each starting with ``#``).

    Raises
    ------
    TypeError
        A value TOML cannot hold (``None``, objects).
    """
    return write_text(path, header + tomli_w.dumps(doc))

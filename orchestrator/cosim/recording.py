"""Recording: one structured numpy array (``time`` + ``comp.var`` columns) and its CSV form.

The CSV has one header line with the column names and one line per recorded tick; Reals are
written as the shortest decimal text that reads back to the same double (pyarrow's writer,
:func:`write_csv`), Integers and Booleans as integers, so a run written twice is
byte-identical and ``read_csv`` restores the exact values. The same array can be written as
Parquet (:func:`write_parquet`); :func:`read_results` reads either.
"""

from __future__ import annotations

import csv
import io
import os
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.cosim.files import atomic_open

__all__ = ["RESULT_FORMATS", "Recorder", "read_csv", "read_parquet", "read_results",
           "select_names", "write_csv", "write_parquet", "write_results"]

RESULT_FORMATS: tuple[str, ...] = ("csv", "parquet")
"""File formats of a run's results: ``results.csv`` (text) or ``results.parquet``
(columnar, pyarrow)."""


def select_names(available: Sequence[str], patterns: Iterable[str] | None,
                 *, where: str = "record") -> list[str]:
    """Pick the variables to record from ``available`` by exact names or glob patterns.

    Parameters
    ----------
    available : sequence of str
        Recordable qualified names, in their natural order.
    patterns : iterable of str or None
        Names or wildcard patterns: ``*`` matches any text, ``?`` one character, brackets
        are literal (``plant.q[*]`` matches ``plant.q[1]`` … ``plant.q[10]``).
        ``None`` selects all.
    where : str
        Key named in the error.

    Returns
    -------
    list of str
        Matching names in the order of ``available``, each once.

    Raises
    ------
    LookupError
        A pattern matches nothing (the message lists all such patterns).
    """
    if patterns is None:
        return list(available)
    chosen: set[str] = set()
    unmatched = []
    for p in patterns:
        rx = _wildcard(p)
        hits = [n for n in available if rx.fullmatch(n)]
        if not hits:
            unmatched.append(p)
        chosen.update(hits)
    if unmatched:
        raise LookupError(f"{where}: no recordable variable matches "
                          + ", ".join(repr(p) for p in unmatched))
    return [n for n in available if n in chosen]


def _wildcard(pattern: str) -> re.Pattern[str]:
    return re.compile(re.escape(pattern).replace(r"\*", ".*").replace(r"\?", "."))


class Recorder:
    """Preallocated row buffer of ``float64`` values, one row per recorded tick.

    Rows are stored by tick index ``k``; the ``time`` column is formed at the end as
    ``t0 + k·h``, the same expression the master steps with.

    Parameters
    ----------
    names : sequence of str
        Column names after ``time``.
    dtypes : sequence of numpy.dtype
        Column dtypes in the final structured array (float64, int64 or int8).
    capacity : int
        Largest number of rows.
    t0, h : float
        Start time and communication step [s].
    """

    def __init__(self, names: Sequence[str], dtypes: Sequence[np.dtype], capacity: int,
                 *, t0: float = 0.0, h: float = 1.0) -> None:
        self.names = list(names)
        self.dtypes = list(dtypes)
        self._buf = np.empty((max(capacity, 1), len(self.names)))
        self._ticks: list[int] = []
        self.t0, self.h = t0, h
        self.n_rows = 0

    def append(self, k: int, values: np.ndarray) -> None:
        """Store the row of tick ``k``: the column values (same order as ``names``)."""
        self._buf[self.n_rows] = values
        self._ticks.append(k)
        self.n_rows += 1

    def to_array(self) -> np.ndarray:
        """Return the recorded rows as a structured array with a ``time`` field first."""
        dtype = np.dtype([("time", np.float64)] + list(zip(self.names, self.dtypes)))
        out = np.empty(self.n_rows, dtype=dtype)
        data = self._buf[: self.n_rows]
        out["time"] = [self.t0 + k * self.h for k in self._ticks]
        for j, (n, dt) in enumerate(zip(self.names, self.dtypes)):
            out[n] = data[:, j] if dt.kind == "f" else np.rint(data[:, j]).astype(dt)
        return out


def write_csv(path: str | os.PathLike[str], records: np.ndarray) -> Path:
    """Write a structured array as CSV with a header line, atomically; returns the path.

    The header is written as :mod:`csv` writes it (names quoted only when needed); the
    rows by pyarrow's CSV writer (about 6× faster than :mod:`csv`, which formats every
    float in Python). Float format: the shortest decimal text that reads back to the same
    double (``float(text)`` is exact), without a trailing ``.0`` on whole numbers and with
    a signed exponent when one is shorter: ``0``, ``-0``, ``0.1``, ``0.00001``, ``1e-7``,
    ``1.5e+300``, ``nan``, ``inf``. Integer fields are plain integers. The write goes
    through :func:`orchestrator.cosim.files.atomic_open` (``<path>.part``, then renamed).
    """
    import pyarrow.csv as pa_csv

    head = io.StringIO()
    csv.writer(head, lineterminator="\n").writerow(records.dtype.names or ())
    table = _arrow_table(records)
    with atomic_open(path, newline="") as fh:
        fh.write(head.getvalue())
        fh.flush()
        pa_csv.write_csv(table, fh.buffer, pa_csv.WriteOptions(include_header=False))
    return Path(path)


def read_csv(path: str | os.PathLike[str]) -> np.ndarray:
    """Read a CSV written by :func:`write_csv` (or any header + numbers CSV) to a structured
    array of ``float64`` columns.

    Raises
    ------
    ValueError
        The file is empty, has no header, or a value is not a number (names file and line).
    """
    path = Path(path)
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    if not rows or not rows[0]:
        raise ValueError(f"{path}: empty CSV file (expected a header line)")
    header = [h.strip() for h in rows[0]]
    if len(set(header)) != len(header):
        raise ValueError(f"{path}: duplicate column names in the header")
    data = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}, line {i}: {len(row)} values for {len(header)} columns")
        try:
            data[i - 2] = [float(v) for v in row]
        except ValueError:
            raise ValueError(f"{path}, line {i}: not a number in {row!r}") from None
    out = np.empty(len(data), dtype=[(h, np.float64) for h in header])
    for j, h in enumerate(header):
        out[h] = data[:, j]
    return out


def _arrow_table(records: np.ndarray) -> Any:
    """A pyarrow table of the structured array's fields (same names, dtypes, values)."""
    import pyarrow as pa
    return pa.table({n: records[n] for n in records.dtype.names or ()})


def write_parquet(path: str | os.PathLike[str], records: np.ndarray) -> Path:
    """Write a structured array as a Parquet file (one column per field, its own dtype,
    exact values), atomically; returns the path."""
    import pyarrow.parquet as pq

    with atomic_open(path, binary=True) as fh:
        pq.write_table(_arrow_table(records), fh)
    return Path(path)


def read_parquet(path: str | os.PathLike[str]) -> np.ndarray:
    """Read a file of :func:`write_parquet` to a structured array (same names and dtypes)."""
    import pyarrow.parquet as pq

    table = pq.read_table(path)
    cols = {n: table.column(n).to_numpy() for n in table.column_names}
    out = np.empty(table.num_rows, dtype=[(n, c.dtype) for n, c in cols.items()])
    for n, c in cols.items():
        out[n] = c
    return out


def write_results(directory: str | os.PathLike[str], records: np.ndarray,
                  fmt: str = "csv") -> Path:
    """Write ``directory/results.csv`` or ``directory/results.parquet``; returns the path."""
    if fmt not in RESULT_FORMATS:
        raise ValueError(f"unknown results format {fmt!r} (one of {', '.join(RESULT_FORMATS)})")
    target = Path(directory) / f"results.{fmt}"
    return write_csv(target, records) if fmt == "csv" else write_parquet(target, records)


def read_results(path: str | os.PathLike[str]) -> np.ndarray:
    """The recorded results of a run: a ``results.csv`` or ``results.parquet`` file, or a
    results directory holding one (structured array with a ``time`` column).

    Raises
    ------
    FileNotFoundError
        A directory without either file.
    """
    p = Path(path)
    if p.is_dir():
        for fmt in RESULT_FORMATS:
            if (p / f"results.{fmt}").is_file():
                p = p / f"results.{fmt}"
                break
        else:
            raise FileNotFoundError(f"{p}: no results.csv or results.parquet")
    return read_parquet(p) if p.suffix == ".parquet" else read_csv(p)

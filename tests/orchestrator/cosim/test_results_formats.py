"""Results files: results.csv and results.parquet hold the same exact values."""

from __future__ import annotations

import numpy as np
import pytest

from orchestrator.cosim.recording import (
    read_csv,
    read_results,
    write_results,
)


def _records(n: int = 257) -> np.ndarray:
    """A structured array like a run's: float columns with awkward values, an int column."""
    rng = np.random.default_rng(3)
    rec = np.empty(n, dtype=[("time", "f8"), ("plant.q[1]", "f8"), ("plant.fallen", "i1"),
                             ("ctrl.u[1]", "f8")])
    rec["time"] = np.arange(n) * 1e-3
    rec["plant.q[1]"] = rng.standard_normal(n) * 10.0 ** rng.integers(-300, 300, n)
    rec["plant.q[1]"][:4] = [0.0, -0.0, 0.1 + 0.2, np.nextafter(1.0, 2.0)]
    rec["plant.fallen"] = rng.integers(0, 2, n)
    rec["ctrl.u[1]"] = rng.uniform(-1e3, 1e3, n)
    return rec


def test_parquet_and_csv_round_trip_exactly(tmp_path):
    """Written as parquet and as CSV, the records read back bit for bit (floats down to the
    sign of zero; the int column keeps its type in parquet), through read_results on the
    file and on the directory."""
    rec = _records()
    (tmp_path / "p").mkdir()
    (tmp_path / "c").mkdir()
    write_results(tmp_path / "p", rec, "parquet")
    write_results(tmp_path / "c", rec, "csv")
    pq = read_results(tmp_path / "p")
    csv = read_results(tmp_path / "c" / "results.csv")
    assert pq.dtype == rec.dtype
    assert pq.dtype.names == csv.dtype.names == rec.dtype.names
    for name in rec.dtype.names:
        a = np.asarray(rec[name], dtype=float)
        for got in (pq[name], csv[name]):
            g = np.asarray(got, dtype=float)
            assert np.array_equal(a.view(np.int64), g.view(np.int64)), name
    assert np.array_equal(read_csv(tmp_path / "c" / "results.csv")["time"], rec["time"])


def test_read_results_names_a_directory_without_results(tmp_path):
    """A directory with neither results file is a FileNotFoundError naming it; an unknown
    format is a ValueError naming the format."""
    with pytest.raises(FileNotFoundError, match="no results.csv or results.parquet"):
        read_results(tmp_path)
    with pytest.raises(ValueError, match="'hdf5'"):
        write_results(tmp_path, _records(8), "hdf5")


def _digits(text: str) -> int:
    """Significant digits of a float's text (mantissa without sign, point, leading zeros)."""
    mantissa = text.lower().split("e")[0].replace("-", "").replace(".", "").lstrip("0")
    return len(mantissa) or 1


def test_csv_float_format_is_the_documented_shortest_round_trip_text(tmp_path):
    """results.csv writes each float as the shortest decimal that reads back to the same
    double, in the documented form (whole numbers without '.0', signed exponents), ints as
    ints, the header as the csv module writes it; every cell parses back to its exact
    value, and has no more significant digits than Python's repr."""
    values = [0.0, -0.0, 0.1, 0.1 + 0.2, 1e-05, 1e-07, 123456789.0, 1.5e300, 5e-324,
              float("nan"), float("inf"), -float("inf")]
    rec = np.zeros(len(values), dtype=[("time", "f8"), ("a, b", "f8"), ("n", "i1")])
    rec["a, b"] = values
    rec["n"] = np.arange(len(values)) % 2
    write_results(tmp_path, rec)
    lines = (tmp_path / "results.csv").read_text().splitlines()
    assert lines[0] == 'time,"a, b",n'
    cells = [ln.split(",")[1] for ln in lines[1:]]
    assert cells == ["0", "-0", "0.1", "0.30000000000000004", "0.00001", "1e-7", "123456789",
                     "1.5e+300", "5e-324", "nan", "inf", "-inf"]
    assert [ln.split(",")[2] for ln in lines[1:4]] == ["0", "1", "0"]
    for text, v in zip(cells, values):
        back = float(text)
        assert (np.isnan(back) and np.isnan(v)) or np.float64(back).view(np.int64) == \
            np.float64(v).view(np.int64)
        assert _digits(text) <= _digits(repr(v)), (text, repr(v))

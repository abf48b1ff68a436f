"""The engine's result files: atomic writes, strict JSON, TOML through tomli-w, CSV quoting."""

from __future__ import annotations

import json
import tomllib

import numpy as np
import pytest

from orchestrator.cosim.files import atomic_open, json_safe, write_json, write_toml
from orchestrator.cosim.recording import read_csv, write_csv
from orchestrator.cosim.sweep.table import read_sweep_csv, write_sweep_csv


def test_toml_round_trips_a_scenario_document(tmp_path):
    """write_toml output reads back equal with tomllib (quoted keys, arrays, nesting)."""
    doc = {"plant": {"fmu": str(tmp_path / "a b.fmu"), "parameters": {"q0[1]": 0.1, "m": 2}},
           "controller": {"type": "pid", "Kp": [1.0, 2.5e-3]}, "output": {"figures": False}}
    assert tomllib.loads(write_toml(tmp_path / "run.toml", doc).read_text()) == doc


@pytest.mark.parametrize("text", ["x\x7fy", 'a"b', "back\\slash", "tab\tnew\nline", "é ∑ 🦿"])
def test_toml_round_trips_awkward_strings(tmp_path, text):
    """Control characters (DEL, tab, newline), quotes, backslashes and non-ASCII strings,
    as keys and values, read back equal with tomllib."""
    doc = {"t": {"s": text, text: [text]}}
    path = write_toml(tmp_path / "s.toml", doc, header="# comment\n")
    assert path.read_text(encoding="utf-8").startswith("# comment\n")
    assert tomllib.loads(path.read_text(encoding="utf-8")) == doc


def test_results_csv_round_trips_quotes_and_commas_in_names(tmp_path):
    """Column names with a quote or a comma are quoted as the csv module reads them back,
    and the values come back exactly."""
    rec = np.zeros(2, dtype=[("time", float), ('a"b', float), ("c,d", float)])
    rec["time"] = [0.0, 0.1]
    rec['a"b'] = [1 / 3, np.nan]
    rec["c,d"] = [-np.inf, 2.5e-300]
    back = read_csv(write_csv(tmp_path / "r.csv", rec))
    assert back.dtype.names == ("time", 'a"b', "c,d")
    for n in rec.dtype.names:
        np.testing.assert_array_equal(back[n], rec[n])


def test_sweep_csv_round_trips_a_quote(tmp_path):
    """A value and a column holding a double quote read back as written."""
    row = {"run_id": "r0", "index": 0, "values": {'p"q': 'a"b'}, "status": "completed",
           "error": 'x "y", z', "summary": {}}
    write_sweep_csv(tmp_path / "sweep.csv", [row], ['p"q'])
    (back,) = read_sweep_csv(tmp_path / "sweep.csv")
    assert back['p"q'] == 'a"b' and back["error"] == 'x "y", z'


def test_atomic_write_leaves_the_old_file_on_failure(tmp_path):
    """A write that fails midway leaves the previous file intact and no .part file."""
    path = tmp_path / "f.txt"
    path.write_text("old")
    with pytest.raises(RuntimeError), atomic_open(path) as fh:
        fh.write("half")
        raise RuntimeError("interrupted")
    assert path.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.txt"]


def test_json_is_strict(tmp_path):
    """Numpy values, tuples, non-string keys and non-finite floats give strict JSON."""
    data = {"a": np.float64(1.5), "b": np.arange(3), "c": (1, float("nan")), 2: np.inf}
    assert json_safe(data) == {"a": 1.5, "b": [0, 1, 2], "c": [1, None], "2": None}
    text = write_json(tmp_path / "s.json", data).read_text()
    assert json.loads(text) == json_safe(data) and text.endswith("}\n")

"""The scenario files under examples/ load, and the own-FMU example runs as documented."""

from __future__ import annotations

import json
import shutil
import tomllib
from pathlib import Path

import pytest
from pythonfmu.builder import FmuBuilder

from orchestrator.cli import main
from orchestrator.exo.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[3]
SWEEP_KEYS = {"base", "grid", "random", "plot"}  # sweep specs live there too (tests/sweep)
TUNING_KEYS = {"exoskeleton", "generic"}  # and tuning files (examples/tuned.toml)
EXAMPLES = sorted(p for p in (ROOT / "examples").rglob("*.toml")
                  if not (SWEEP_KEYS | TUNING_KEYS) & set(tomllib.loads(p.read_text())))


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_loads(path):
    """Every example scenario is valid (all sections and keys known, values in range)."""
    sc = load_scenario(path)
    assert sc.source == path


def test_example_tuning_file_holds_the_three_tuned_laws():
    """examples/tuned.toml (exocosim tune's output) is a tuning file make_config reads, with
    a gain table for each law; its PID and TDE-iPIDESMC tables are the packaged defaults."""
    from controller.factory import make_config
    path = ROOT / "examples" / "tuned.toml"
    tables = tomllib.loads(path.read_text())["exoskeleton"]
    for kind in ("pid", "tde-ipid", "tde-ipidesmc"):
        cfg = make_config(kind, dt=1e-3, tuning=path)
        assert all(list(getattr(cfg, k)) == v for k, v in tables[kind].items()), kind
        same = cfg == make_config(kind, dt=1e-3)
        assert same == (kind != "tde-ipid"), kind


def test_own_fmu_example_runs_as_documented(tmp_path, monkeypatch):
    """The own-FMU example runs after building its FMU with pythonfmu, as its comment says."""
    work = tmp_path / "own_fmu"
    shutil.copytree(ROOT / "examples" / "own_fmu", work)
    FmuBuilder.build_FMU(ROOT / "tests/orchestrator/fmus/TwoJoint.py", dest=work)
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--config", str(work / "two_joint.toml"), "--controller",
                 "tde-ipid", "--no-figures"]) == 0
    s = json.loads((tmp_path / "results/own_fmu/summary.json").read_text())
    assert s["status"] == "completed" and max(s["rms_error_rad"]) < 0.005

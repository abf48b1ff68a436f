"""`exocosim tune` end to end on a real LocalCluster: files, determinism, --resume."""

from __future__ import annotations

import csv
import tomllib
from pathlib import Path

import pytest

from orchestrator.cli import main
from tests.tuning.conftest import procedure_text


def _config(tmp_path: Path, fmu: Path) -> Path:
    cfg = tmp_path / "tiny.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\n\n[master]\nstop_time = 0.3\n')
    return cfg


def _tune(cfg: Path, out: Path, budget: int, *extra: str) -> None:
    assert main(["tune", "--controller", "pid", "--budget", str(budget), "--cases", "nominal",
                 "--config", str(cfg), "--workers", "1", "--out", str(out), "--seed", "3",
                 *extra]) == 0


def _trials(out: Path) -> list:
    import optuna

    from orchestrator.exo.tuning.study import open_storage
    return optuna.load_study(study_name="tune-pid", storage=open_storage(out)).trials


def test_tune_writes_its_files_same_seed_same_file_and_resumes(plant_fmu_path, tmp_path):
    """Two trials × one 0.3 s walk: tuned.toml (a tuning file make_config reads), tune.csv
    (one row per trial) and the convergence plot are written; the same seed gives a
    byte-identical tuned.toml; --resume after a stopped trial reaches the larger budget
    walking only the new trials (stored walks untouched)."""
    from optuna.trial import TrialState

    from controller.factory import make_config

    cfg = _config(tmp_path, plant_fmu_path)
    a, b = tmp_path / "a", tmp_path / "b"
    _tune(cfg, a, 2)
    _tune(cfg, b, 2)
    text = (a / "tuned.toml").read_text()
    assert text == (b / "tuned.toml").read_text()
    tuned = tomllib.loads(text)
    kp = tuned["exoskeleton"]["pid"]["Kp"]
    assert len(kp) == 10
    assert list(make_config("pid", dt=1e-3, tuning=a / "tuned.toml").Kp) == kp
    with open(a / "tune.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert [r["trial"] for r in rows] == ["0", "1"] and rows[0]["factor.Kp_knee"] == "1.0"
    assert (a / "convergence_pid.png").stat().st_size > 0

    # a stopped tuning: one trial asked and never told
    import optuna

    from orchestrator.exo.tuning.study import open_storage
    study = optuna.load_study(study_name="tune-pid", storage=open_storage(a))
    stale = study.ask({k: optuna.distributions.FloatDistribution(0.1, 10.0, log=True)
                       for k in _trials(a)[0].params})
    walks = sorted((a / "walks" / "pid" / "runs").glob("*/summary.json"))
    before = {p: p.stat().st_mtime_ns for p in walks}
    assert len(before) == 2
    _tune(cfg, a, 4, "--resume")
    trials = _trials(a)
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    assert len(done) == 4
    assert [t.number for t in trials if t.state == TrialState.FAIL] == [stale.number]
    assert done[2].params == stale.params  # the stopped trial is walked, not replaced
    assert {p: p.stat().st_mtime_ns for p in walks} == before  # nothing walked again
    assert len(list((a / "walks" / "pid" / "runs").glob("*/summary.json"))) == 4


@pytest.mark.parametrize("argv, message", [
    (["--controller", "lqr"], "unknown controller 'lqr'"),
    (["--budget", "0"], "--budget must be a whole number >= 1"),
    (["--budget", "3"], "less than one trial"),
    (["--tuning", "/nonexistent/tuned.toml"], "cannot be read"),
    (["--tuning", "{short}"], "exoskeleton.pid.Kp: must be a scalar or have 10 entries"),
    (["--tuning", "{binary}"], ""),
])
def test_bad_input_is_one_line_before_any_walk(tmp_path, capsys, argv, message):
    """Unknown law, budget < 1 or < one trial, an unreadable tuning file, one for another
    joint count or not TOML: exit 1 with one line on stderr, nothing written to DIR."""
    text = procedure_text()
    short = tmp_path / "short.toml"
    short.write_text(text + "\n[exoskeleton.pid]\nKp = [1.0, 2.0, 3.0]\n")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x00\xff[exoskeleton")
    argv = [a.format(short=short, binary=binary) for a in argv]
    out = tmp_path / "out"
    assert main(["tune", *argv, "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("exocosim tune: error:")
    assert message in err
    assert not (out / "walks").exists()

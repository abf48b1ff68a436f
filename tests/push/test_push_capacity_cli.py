"""``exocosim push-capacity`` on real walks (a small budget): files, table and bisection."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestrator.cli import main


@pytest.mark.slow
def test_command_bisects_real_walks_and_writes_table_json_and_plot(plant_fmu_path, tmp_path,
                                                                   capsys):
    """PID with step adjustment, pushed left mid single support: a 40 N·s push ends the
    walk (measured: it falls) and 20 N·s is survived, so two walks give 20 N·s with the
    bracket [20, 40] N·s; the JSON, the table and the polar plot are written; a rerun with
    --resume reuses both walks."""
    base = tmp_path / "base.toml"
    base.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\n')
    out = tmp_path / "pc"
    args = ["push-capacity", "--config", str(base), "--laws", "pid", "--directions", "left",
            "--loads", "0", "--actuators", "ideal", "--step-adjust", "on", "--max-impulse", "40", "--tolerance", "20",
            "--workers", "1", "--out", str(out)]
    assert main(args) == 0
    err = capsys.readouterr().err
    assert "round 1: 1 walks" in err and "round 2: 1 walks" in err
    doc = json.loads((out / "push_capacity.json").read_text())
    (cell,) = doc["cells"]
    assert (cell["law"], cell["direction"], cell["step_adjust"]) == ("pid", "left", True)
    assert [w["impulse_Ns"] for w in cell["walks"]] == [40.0, 20.0]
    assert [w["walk_success"] for w in cell["walks"]] == [False, True]
    assert cell["capacity_Ns"] == 20.0 and cell["fail_Ns"] == 40.0
    assert "| pid | ideal | 0 | on | 20.0 |" in (out / "push_capacity.md").read_text()
    assert (out / "push_capacity.png").stat().st_size > 10_000
    assert main([*args, "--resume", "--no-plots"]) == 0
    assert json.loads((out / "push_capacity.json").read_text()) == doc


def test_unknown_direction_is_a_one_line_error(capsys):
    """A direction outside forward/back/left/right is refused by the parser."""
    with pytest.raises(SystemExit):
        main(["push-capacity", "--directions", "up"])
    assert "invalid choice: 'up'" in capsys.readouterr().err


def test_negative_load_is_a_one_line_error(capsys, tmp_path: Path):
    """A negative payload is refused before any walk, naming --loads."""
    assert main(["push-capacity", "--loads", "-5", "--out", str(tmp_path)]) == 1
    assert "--loads must be >= 0 kg" in capsys.readouterr().err

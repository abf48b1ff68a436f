"""``exocosim plan``: writes plan.csv, plan_summary.json and the three figures; bad config
values give a one-line error naming the key and exit status 1."""

from __future__ import annotations

import json

import numpy as np
import pytest

from controller.gait.io import csv_columns
from orchestrator.cli import main


def test_plan_command_writes_outputs(tmp_path, capsys):
    """The command writes the CSV (header + one row per sample), the summary keys and PNGs."""
    out = tmp_path / "p"
    assert main(["plan", "--steps", "1", "--out", str(out)]) == 0
    summary = json.loads((out / "plan_summary.json").read_text())
    for key in ("zmp_in_support_fraction", "min_zmp_margin_m", "J", "x_sd", "x_ed", "y_sd",
                "y_ed", "n_steps"):
        assert key in summary
    assert summary["n_steps"] == 3 and summary["zmp_in_support_fraction"] == 1.0
    data = np.loadtxt(out / "plan.csv", delimiter=",", skiprows=1)
    header = (out / "plan.csv").read_text().splitlines()[0].split(",")
    assert header == csv_columns() and data.shape == (summary["n_samples"], len(header))
    for name in ("fig7_ankle.png", "fig8_hip.png", "fig9_stick_zmp.png"):
        assert (out / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "min margin" in capsys.readouterr().out


@pytest.mark.parametrize("text, key", [
    ("T_d = 0.9", "gait.T_d"),
    ("D_s = -0.3", "gait.D_s"),
    ("H = 0.05", "gait.H"),
    ("speed = 2.0", "gait.speed"),
])
def test_plan_command_bad_config_one_line_error(tmp_path, capsys, text, key):
    """A bad [gait] value exits 1 with one stderr line that names the dotted key."""
    cfg = tmp_path / "g.toml"
    cfg.write_text(f"[gait]\nsteps = 0\n{text}\n")
    assert main(["plan", "--config", str(cfg), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and f"error: {key}:" in err

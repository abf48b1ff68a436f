"""`exocosim compare` on the exoskeleton FMU: files, table, and the measured ordering."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.commands.compare import CONTROLLERS, comparison_table


def test_comparison_table_lists_every_controller_in_degrees():
    """The Markdown table has one row per controller with errors converted to degrees."""
    s = {"pid": {"status": "completed", "steps_completed": 3, "fall_time_s": None,
                 "rms_error_rad": [np.pi / 180.0] * 5, "max_error_rad": [0.0] * 5,
                 "rms_torque_Nm": [1.0] * 5, "peak_torque_Nm": [2.0] * 5}}
    text = comparison_table(s)
    assert "| pid | completed | 3 | – | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 |" in text
    assert "1.0 / 2.0" in text


@pytest.mark.slow
def test_compare_fixed_base_model_free_laws_beat_pid(plant_fmu_path, tmp_path):
    """Pelvis held (rehabilitation frame), the whole default gait, same walking tuning
    procedure: both TDE laws' RMS errors are ≤ 0.5× PID's on each of joints 1-5
    (TDE-iPIDESMC is not ≤ TDE-iPID on every joint: measured, not asserted)."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\n')
    out = tmp_path / "cmp"
    assert main(["compare", "--config", str(cfg), "--base", "fixed",
                 "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert list(data) == list(CONTROLLERS)
    pid = np.asarray(data["pid"]["rms_error_rad"][:5])
    for law in ("tde-ipid", "tde-ipidesmc"):
        assert data[law]["status"] == "completed"
        assert np.all(np.asarray(data[law]["rms_error_rad"][:5]) <= 0.5 * pid)
    md = (out / "comparison.md").read_text()
    assert all(f"| {c} |" in md for c in CONTROLLERS)
    assert (out / "compare_tracking.png").is_file() and (out / "compare_torque.png").is_file()

"""`exocosim compare` on the exoskeleton FMU: files, table, and the measured ordering, on the
paper's ideal joints (``actuators = "ideal"``, where these figures were measured; the
harmonic-drive ordering is tests/walking/test_hardware_walk.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from controller.factory import KINDS
from orchestrator.cli import main
from orchestrator.exo.commands.compare import comparison_table


def test_comparison_table_lists_every_controller_in_degrees():
    """The Markdown table has one row per controller with errors converted to degrees."""
    s = {"pid": {"status": "completed", "steps_completed": 3, "fall_time_s": None,
                 "rms_error_rad": [np.pi / 180.0] * 5, "max_error_rad": [0.0] * 5,
                 "rms_torque_Nm": [1.0] * 5, "peak_torque_Nm": [2.0] * 5}}
    text = comparison_table(s)
    assert "| pid | completed | 3 | – | 1.00 | 1.00 | 1.00 | 1.00 | 1.00 |" in text
    assert "1.0 / 2.0" in text


def _compare(tmp_path, fmu, *extra: str, dq0: float = 0.0) -> dict:
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nactuators = "ideal"\nq0_perturbation = {dq0!r}\n')
    out = tmp_path / "cmp"
    assert main(["compare", "--config", str(cfg), "--out", str(out), *extra]) == 0
    data = json.loads((out / "comparison.json").read_text())
    assert list(data) == list(KINDS)
    md = (out / "comparison.md").read_text()
    assert all(f"| {c} |" in md for c in KINDS)
    return data


@pytest.mark.slow
def test_compare_flat_tde_ipidesmc_beats_pid_and_tde_ipid(plant_fmu_path, tmp_path,
                                                          q0_perturbation):
    """Flat ground, floating base, the common procedure (--tuning common): both TDE laws
    walk the plan, PID falls, and TDE-iPIDESMC's RMS error on each of joints 1-5 is ≤ 0.5×
    PID's (measured ≤ 0.22× in eight variants: OpenBLAS Haswell and SkylakeX, each with the
    start perturbed by 0, ±1e-12, 3e-12 rad; PID, whose gains are Mbar × the error gains,
    collapses after 2 s); nominal and perturbed (figures for the nominal run). Which TDE law
    tracks better on one walk is within the spread (ESMC / iPID tracked error summed over
    joints 1-5: 0.57-1.28 over those eight), so it is not asserted here; the held-out
    comparison pairs 20 walks for that (tests/walking/test_heldout.py)."""
    nominal = q0_perturbation == 0.0
    data = _compare(tmp_path, plant_fmu_path, "--tuning", "common",
                    *(() if nominal else ("--no-figures",)), dq0=q0_perturbation)
    esmc = np.asarray(data["tde-ipidesmc"]["rms_error_rad"][:5])
    assert data["tde-ipidesmc"]["status"] == "completed"
    assert data["tde-ipidesmc"]["steps_completed"] >= 12
    for law in ("tde-ipid", "tde-ipidesmc"):  # both model-free laws walk the whole plan
        assert data[law]["walk_success"] is True, (law, data[law]["fall_time_s"])
    assert data["pid"]["walk_success"] is False  # the common procedure's PID falls (~2 s)
    assert np.all(esmc <= 0.5 * np.asarray(data["pid"]["rms_error_rad"][:5]))
    assert all(data[c]["peak_torque_Nm"] is not None for c in KINDS)
    if not nominal:
        return
    assert (tmp_path / "cmp" / "compare_tracking.png").is_file()
    assert (tmp_path / "cmp" / "compare_torque.png").is_file()


@pytest.mark.slow
def test_compare_fixed_base_model_free_laws_beat_pid(plant_fmu_path, tmp_path,
                                                     q0_perturbation):
    """Pelvis held (rehabilitation frame), whole default gait, the common procedure: both TDE
    laws' RMS errors are ≤ 0.5× PID's on each of joints 1-5 (TDE-iPIDESMC is ~3 % above
    TDE-iPID here: measured, not asserted); nominal and with the start perturbed."""
    data = _compare(tmp_path, plant_fmu_path, "--base", "fixed", "--no-figures",
                    "--tuning", "common", dq0=q0_perturbation)
    pid = np.asarray(data["pid"]["rms_error_rad"][:5])
    for law in ("tde-ipid", "tde-ipidesmc"):
        assert data[law]["status"] == "completed"
        assert np.all(np.asarray(data[law]["rms_error_rad"][:5]) <= 0.5 * pid)

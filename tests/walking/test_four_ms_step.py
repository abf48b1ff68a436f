"""The 4 ms communication step: which loop breaks (issue 23, item 5).

At h = 4 ms on the paper's ideal joints PID and TDE-iPID fall walking (the envelope's
4 ms cell) while TDE-iPIDESMC walks. With the pelvis held (fixed base, the same walking
reference, no contact and no stabiliser) every law's joint loop holds at 4 ms, so what
breaks there is the balance loop of the free-floating walk. On the harmonic-drive joints
the TDE laws' joint loop itself degrades at 4 ms (the sample period adds to the 1 ms
delay and the 2.55 ms torque lag, and TDE's u(t - L) no longer describes the present
dynamics), while PID's holds. Measured (4 s, OpenBLAS Haswell), mean RMS / max error over
the 10 joints: ideal PID 0.61 / 4.9 deg, TDE-iPID 0.03 / 0.2, TDE-iPIDESMC 0.12 / 0.7;
harmonic-drive PID 0.19 / 0.9, TDE-iPID 2.11 / 18.8, TDE-iPIDESMC 2.64 / 33.9 deg. A held
pelvis has no contact, so these are not chaotic; thresholds are about 1.3x the measured
values (or half of them, for the degradation).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from orchestrator.cli import main

pytestmark = pytest.mark.slow


def _held(tmp_path, fmu, law: str, actuators: str) -> dict:
    cfg = tmp_path / f"{law}_{actuators}.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nbase = "fixed"\nactuators = "{actuators}"\n'
                   f'[controller]\ntype = "{law}"\n[master]\nstep = 0.004\nstop_time = 4.0\n'
                   '[output]\nfigures = false\n')
    out = tmp_path / f"out_{law}_{actuators}"
    assert main(["run", "--config", str(cfg), "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["status"] == "completed" and s["comm_step_s"] == 0.004
    return s


@pytest.mark.parametrize(("law", "rms_deg", "max_deg"), [
    ("pid", 0.8, 6.5), ("tde-ipid", 0.05, 0.3), ("tde-ipidesmc", 0.16, 1.0)])
def test_every_joint_loop_holds_at_4_ms_on_ideal_joints(plant_fmu_path, tmp_path, law,
                                                        rms_deg, max_deg):
    """Pelvis held, ideal joints, h = 4 ms: the law tracks the walking reference (mean RMS
    and max error below the law's bounds) - the joint loop is not what breaks walking."""
    s = _held(tmp_path, plant_fmu_path, law, "ideal")
    assert math.degrees(np.mean(s["rms_error_rad"])) < rms_deg
    assert math.degrees(np.max(s["max_error_rad"])) < max_deg


def test_on_harmonic_drives_the_tde_joint_loops_degrade_at_4_ms(plant_fmu_path, tmp_path):
    """Pelvis held, harmonic-drive joints, h = 4 ms: PID still tracks (mean RMS < 0.25 deg,
    max < 1.2 deg) while both TDE laws' errors grow past 1 deg RMS and 9 deg max."""
    pid = _held(tmp_path, plant_fmu_path, "pid", "harmonic-drive")
    assert math.degrees(np.mean(pid["rms_error_rad"])) < 0.25
    assert math.degrees(np.max(pid["max_error_rad"])) < 1.2
    for law in ("tde-ipid", "tde-ipidesmc"):
        s = _held(tmp_path, plant_fmu_path, law, "harmonic-drive")
        assert math.degrees(np.mean(s["rms_error_rad"])) > 1.0, law
        assert math.degrees(np.max(s["max_error_rad"])) > 9.0, law

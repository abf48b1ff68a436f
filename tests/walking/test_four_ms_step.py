"""The 4 ms communication step: which loop breaks (issue 23, item 5).

At h = 4 ms on the paper's ideal joints PID and TDE-iPID fall walking (the envelope's
4 ms cell) while TDE-iPIDESMC walks. With the pelvis held (fixed base, the same walking
reference, no contact and no stabiliser) every law's joint loop holds at 4 ms, so what
breaks there is the balance loop of the free-floating walk. On the harmonic-drive joints
the TDE laws' joint loop broke at 4 ms while PID's held, and what broke it was the
acceleration they read: the plant's ``ddq``, the encoder angle differenced twice over the
last 1 ms DART step (one 14-bit count is 3.8e2 rad/s^2), one snapshot per 4 ms period.
Feeding TDE a model of the 2.55 ms torque lag instead of the command changed little
(TDE-iPID 2.1 -> 2.5 deg RMS); differencing the encoder velocity over the law's own period
(``estimate_ddy``, now in the packaged harmonic-drive tuning; the same numbers at 1 ms)
holds it. Measured (4 s, OpenBLAS Haswell), mean RMS / max error over the 10 joints:
ideal PID 0.61 / 4.9 deg, TDE-iPID 0.03 / 0.2, TDE-iPIDESMC 0.12 / 0.7; harmonic-drive
PID 0.19 / 0.9, TDE-iPID 0.14 / 0.68, TDE-iPIDESMC 0.19 / 0.88 deg, and reading ``ddq``
TDE-iPID 2.1 / 14.4, TDE-iPIDESMC 1.6 / 16.9 deg. A held pelvis has no contact, so these
are not chaotic; thresholds are about 1.3x the measured values (or below half of them,
for the broken loop). Walking at 2 ms on harmonic drives is asserted too (chaotic: over
4 starts).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from orchestrator.cli import main

pytestmark = pytest.mark.slow


def _held(tmp_path, fmu, law: str, actuators: str, controller: str = "") -> dict:
    name = f"{law}_{actuators}_{len(controller)}"
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nbase = "fixed"\nactuators = "{actuators}"\n'
                   f'[controller]\ntype = "{law}"\n{controller}[master]\nstep = 0.004\n'
                   'stop_time = 4.0\n[output]\nfigures = false\n')
    out = tmp_path / f"out_{name}"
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


def test_on_harmonic_drives_every_joint_loop_holds_at_4_ms(plant_fmu_path, tmp_path):
    """Pelvis held, harmonic-drive joints, h = 4 ms, packaged harmonic-drive tuning (the TDE
    laws difference the encoder velocity over their own period, ``estimate_ddy``): every
    law tracks (mean RMS / max error below about 1.3x the measured PID 0.19 / 0.9, TDE-iPID
    0.14 / 0.68, TDE-iPIDESMC 0.19 / 0.88 deg)."""
    for law, rms_deg, max_deg in (("pid", 0.25, 1.2), ("tde-ipid", 0.19, 0.9),
                                  ("tde-ipidesmc", 0.25, 1.15)):
        s = _held(tmp_path, plant_fmu_path, law, "harmonic-drive")
        assert math.degrees(np.mean(s["rms_error_rad"])) < rms_deg, law
        assert math.degrees(np.max(s["max_error_rad"])) < max_deg, law


def test_on_harmonic_drives_the_plants_ddq_breaks_the_tde_loops_at_4_ms(plant_fmu_path,
                                                                        tmp_path):
    """The loop that broke at 4 ms: the same held runs with the TDE laws reading the plant's
    ``ddq`` (``estimate_ddy = false``: the 14-20 bit encoder angle differenced twice over
    the last 1 ms DART step, one snapshot per 4 ms period) pass 1 deg RMS and 9 deg max
    (measured TDE-iPID 2.1 / 14.4, TDE-iPIDESMC 1.6 / 16.9 deg)."""
    for law in ("tde-ipid", "tde-ipidesmc"):
        s = _held(tmp_path, plant_fmu_path, law, "harmonic-drive", "estimate_ddy = false\n")
        assert math.degrees(np.mean(s["rms_error_rad"])) > 1.0, law
        assert math.degrees(np.max(s["max_error_rad"])) > 9.0, law


def _hd_walk(plant_fmu_path, tmp_path, law: str, payload: float, step: float) -> dict:
    """``summary.json`` of the default walk on harmonic drives with ``law``, ``payload``
    [kg] on the pelvis and communication step ``step`` [s]."""
    cfg = tmp_path / "walk.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nactuators = "harmonic-drive"\n'
                   f'[plant.parameters]\npayload_mass = {payload}\n'
                   f'[controller]\ntype = "{law}"\n[master]\nstep = {step!r}\n'
                   '[output]\nfigures = false\n')
    out = tmp_path / "out"
    main(["run", "--config", str(cfg), "--out", str(out)])
    return json.loads((out / "summary.json").read_text())


@pytest.mark.parametrize(("law", "payload"), [("tde-ipid", 0.0), ("tde-ipid", 20.0),
                                              ("tde-ipidesmc", 20.0)])
def test_on_harmonic_drives_the_tde_laws_walk_at_2_ms(plant_fmu_path, tmp_path, law,
                                                      payload):
    """The default walk on harmonic drives at h = 2 ms is a ``walk_success`` (before
    ``estimate_ddy`` both TDE laws fell at 1.9-2.7 s). Measured over 4 starts (q0 perturbed
    by 0, +-1e-12, 3e-12 rad): TDE-iPID 4 of 4 at 0 and at 20 kg, TDE-iPIDESMC 4 of 4 at
    20 kg (at 0 kg 3 of 4: one start falls at 5.6 s, so that cell is not asserted). Not
    clean: 6-16 unplanned lifts of 0.06-0.3 s, mostly at touchdowns."""
    s = _hd_walk(plant_fmu_path, tmp_path, law, payload, 0.002)
    assert s["walk_success"] is True, (s["status"], s["fall_time_s"])
    assert s["landing_error_max_m"] < 0.05


@pytest.mark.parametrize("payload", [0.0, 20.0])
def test_on_harmonic_drives_tde_ipidesmc_walks_at_half_a_millisecond(plant_fmu_path,
                                                                     tmp_path, payload):
    """At h = 0.5 ms the encoders (read once per 1 ms DART period) move every other
    sample; the harmonic-drive tuning's 1 ms estimate window (``tde_window``) averages the
    two. TDE-iPIDESMC's default walk is then a ``walk_success`` at 0 and 20 kg: measured in
    4 of 4 starts each (q0 perturbed by 0, +-1e-12, 3e-12 rad; TDE-iPID 8 of 8 too), 3 of
    the 16 clean. Before the window it fell at 0 and 20 kg (6.0 and 8.8 s with
    ``estimate_ddy``, 7.8 s reading ``ddq``)."""
    s = _hd_walk(plant_fmu_path, tmp_path, "tde-ipidesmc", payload, 0.0005)
    assert s["walk_success"] is True, (s["status"], s["fall_time_s"])
    assert s["landing_error_max_m"] < 0.05

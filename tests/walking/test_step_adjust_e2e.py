"""Capture-point step adjustment on real walks through the plant FMU, on the paper's ideal
joints (``actuators = "ideal"``, where it was measured; on harmonic drives the sensors' noise
triggers adjustments unpushed, docs/walking.md).

The push: 255 N for 0.1 s (25.5 N·s) to the left at 4.82 s, the middle of the fifth single
support (right stance, left swing), PID, no load. ``exocosim push-capacity --laws pid
--loads 0 --directions left --actuators ideal --tolerance 1`` puts PID's leftward capacity
at 23.1 N·s without step adjustment (it fell at 23.8) and at ≥ 26.9 N·s with it. Measured
on the nominal walk and the three ~1e-12 rad perturbations (OpenBLAS Haswell): without step
adjustment three of the four fall, at 7.08-7.30 s, and the fourth stumbles (a 0.138 s
stance-foot lift); with it all four are clean_walk, landing within 0.012-0.036 m of the
aimed footprint (0.084-0.134 m from the plan's), pelvis height fraction >= 0.987. Before
the start gait kept both feet loaded (GaitPlan.min_ds_margin) the push was 26.5 N·s and
step adjustment needed the contact handover to be clean; now the handover is not needed
and not better (2 of 4 clean at this push).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestrator.cli import main
from tests.walking.conftest import perturbed_plant

PUSH = ('[controller]\ntype = "pid"\n'
        "[disturbance]\npush_force = 255.0\npush_direction = [0.0, 1.0, 0.0]\n"
        "push_time = 4.82\npush_duration = 0.1\n")
"""A 25.5 N·s leftward push mid single support (mid swing of the left foot)."""


def _walk(tmp_path: Path, fmu: Path, q0_perturbation: float, adjust: bool,
          contact: bool = False) -> dict:
    cfg = tmp_path / f"walk_{adjust}_{contact}.toml"
    cfg.write_text(perturbed_plant(fmu, q0_perturbation, "ideal") + PUSH
                   + f"[stabilizer]\nstep_adjust = {str(adjust).lower()}\n"
                   + f"contact_handover = {str(contact).lower()}\n")
    out = tmp_path / f"out_{adjust}_{contact}"
    main(["run", "--config", str(cfg), "--out", str(out), "--no-figures"])
    return json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_a_push_that_fells_the_walk_is_caught_by_the_adjusted_step(plant_fmu_path, tmp_path,
                                                                    q0_perturbation):
    """The mid-swing lateral push ends the clean walk without step adjustment (it falls, or
    a stance foot lifts for over 0.1 s); with it the same walk is a clean_walk: no unplanned
    lift, every swing lands once within 0.05 m of its aimed footprint, which is over 0.06 m
    from the plan's (the steps were moved), and the pelvis stays above 98 % of its height."""
    off = _walk(tmp_path, plant_fmu_path, q0_perturbation, False)
    assert off["clean_walk"] is False
    assert off["fallen"] is True or off["unplanned_lift_max_s"] > 0.1, off["fall_time_s"]
    on = _walk(tmp_path, plant_fmu_path, q0_perturbation, True)
    assert on["walk_success"] is True and on["clean_walk"] is True
    assert on["unplanned_lifts"] == 0 and on["extra_touchdowns"] == 0
    assert on["steps_completed"] == on["steps_planned"]
    assert on["landing_error_max_m"] < 0.05 and on["landing_error_plan_max_m"] > 0.06
    assert on["min_pelvis_height_fraction"] > 0.98


@pytest.mark.slow
def test_contact_handover_keeps_the_caught_push_walking(plant_fmu_path, tmp_path,
                                                        q0_perturbation):
    """With support handed over on measured contact as well (``contact_handover``, 40 N on,
    20 N off) the pushed walk with step adjustment is a walk_success, one landing per swing
    within 0.05 m of the aimed footprint (measured 0.007-0.028 m), pelvis above 98 %
    (>= 0.987), in all four start perturbations; clean in two of them (the others keep one or
    two lifts of 0.088-0.090 s), so clean_walk is not claimed."""
    on = _walk(tmp_path, plant_fmu_path, q0_perturbation, True, contact=True)
    assert on["walk_success"] is True and on["extra_touchdowns"] == 0
    assert on["steps_completed"] == on["steps_planned"]
    assert on["landing_error_max_m"] < 0.05
    assert on["min_pelvis_height_fraction"] > 0.98

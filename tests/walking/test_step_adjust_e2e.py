"""Capture-point step adjustment on real walks through the plant FMU, on the paper's ideal
joints (``actuators = "ideal"``, where it was measured; on harmonic drives the sensors' noise
triggers adjustments unpushed, docs/walking.md).

The push: 265 N for 0.1 s (26.5 N·s) to the left at 4.82 s, the middle of the fifth single
support (right stance, left swing), PID, no load; ``exocosim push-capacity`` puts PID's
leftward capacity without step adjustment below it. Measured on the nominal walk and the
three ~1e-12 rad perturbations (OpenBLAS Haswell): without step adjustment all four fall,
at 7.05-7.97 s; with it all four are walk_success, landing within 0.018-0.041 m of the
aimed footprint (0.107-0.165 m from the plan's), pelvis height fraction >= 0.982, no extra
touchdown. Two of the four are clean_walk; the other two keep one or two unplanned lifts
(0.034 s; 0.20 s) after the adjusted step, so clean_walk is not claimed here.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from orchestrator.cli import main
from tests.walking.conftest import perturbed_plant

PUSH = ('[controller]\ntype = "pid"\n'
        "[disturbance]\npush_force = 265.0\npush_direction = [0.0, 1.0, 0.0]\n"
        "push_time = 4.82\npush_duration = 0.1\n")
"""A 26.5 N·s leftward push mid single support (mid swing of the left foot)."""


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
    """The mid-swing lateral push fells the walk without step adjustment; with it the walk
    succeeds, every swing lands once within 0.05 m of its aimed footprint (which is over
    0.1 m from the plan's: the steps were moved), and the pelvis stays above 95 % of its
    height."""
    off = _walk(tmp_path, plant_fmu_path, q0_perturbation, False)
    assert off["fallen"] is True and off["walk_success"] is False
    on = _walk(tmp_path, plant_fmu_path, q0_perturbation, True)
    assert on["walk_success"] is True and on["fallen"] is False
    assert on["extra_touchdowns"] == 0 and on["steps_completed"] == on["steps_planned"]
    assert on["landing_error_max_m"] < 0.05 and on["landing_error_plan_max_m"] > 0.1
    assert on["min_pelvis_height_fraction"] > 0.95


@pytest.mark.slow
def test_contact_handover_makes_the_caught_push_a_clean_walk(plant_fmu_path, tmp_path,
                                                             q0_perturbation):
    """With support handed over on measured contact (``contact_handover``, its default
    40 N on, 20 N off) the pushed walk with step adjustment is a clean_walk: no unplanned
    lift, one landing per swing, within 0.05 m of the aimed footprint (measured
    0.009-0.040 m) and over 0.1 m from the plan's (0.104-0.131 m), pelvis above 98 % of
    its height (measured >= 0.983), in all four start perturbations (without the handover
    two of the four keep unplanned lifts)."""
    on = _walk(tmp_path, plant_fmu_path, q0_perturbation, True, contact=True)
    assert on["walk_success"] is True and on["clean_walk"] is True
    assert on["unplanned_lifts"] == 0 and on["extra_touchdowns"] == 0
    assert on["steps_completed"] == on["steps_planned"]
    assert on["landing_error_max_m"] < 0.05 and on["landing_error_plan_max_m"] > 0.1
    assert on["min_pelvis_height_fraction"] > 0.98

"""Stumble metrics on real walks: the default walk and a pushed walk through the plant FMU,
on the paper's ideal joints (``actuators = "ideal"``).

Measured on the nominal walk and the three ~1e-12 rad perturbations (OpenBLAS Haswell): the
default walk has 12 touchdowns for 12 swings, no extra touchdown, landings within 14 mm of
the plan's footprints and 3.3 mm of the aimed ones (re-anchored),
pelvis height fraction 0.998, drift under 1 mm, no joint-stop time, and one unplanned lift
of 0.051 s (the rear foot after the closing step lands, 0.8 mm up). The push of
:data:`PUSH` gives 2 unplanned lifts of up to 0.136-0.140 s (both feet, right after it).
The default stairs walk (the hip path replanned on stairs, the plan's foot pitch kept) is a
clean walk: no unplanned lift (8 before), no time on a joint stop (1.5 s before), its
reference 0.0217 rad from joint 2's limit, landings within 2 mm, ankle-pitch errors under
1 deg (23 deg before).
"""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from orchestrator.cli import main

ROOT = Path(__file__).resolve().parents[2]

PUSH = ("[plant.parameters]\npayload_mass = 20.0\n"
        "[disturbance]\npush_force = 200.0\npush_direction = [0.0, 1.0, 0.0]\n"
        "push_time = 4.82\npush_duration = 0.1\n")
"""A 20 N·s leftward push mid single support (the envelope's push cell) on a 20 kg payload."""


def _walk(tmp_path: Path, fmu: Path, q0_perturbation: float, body: str = "") -> dict:
    cfg = tmp_path / "walk.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nactuators = "ideal"\n'
                   f'q0_perturbation = {q0_perturbation!r}\n{body}')
    out = tmp_path / "out"
    main(["run", "--config", str(cfg), "--out", str(out), "--no-figures"])
    return json.loads((out / "summary.json").read_text())


@pytest.mark.slow
def test_default_walk_lands_every_swing_once_with_one_short_lift(plant_fmu_path, tmp_path,
                                                                 q0_perturbation):
    """Default walk: 12 touchdowns for 12 swings, no extra touchdown, landings within 5 cm,
    no crouch, drift or joint-stop time, but one unplanned lift of 0.035-0.07 s, so it is a
    walk_success and not a clean_walk."""
    s = _walk(tmp_path, plant_fmu_path, q0_perturbation)
    assert s["steps_completed"] == s["steps_planned"] == 12 and s["extra_touchdowns"] == 0
    assert s["walk_success"] is True
    # aimed footprints (the plan's plus the re-anchoring shift) vs the plan's
    assert s["landing_error_max_m"] < 0.01 and \
        s["landing_error_max_m"] < s["landing_error_plan_max_m"] < 0.03
    assert s["min_pelvis_height_fraction"] > 0.99 and abs(s["lateral_drift_m"]) < 0.01
    assert s["joint_limit_time_s"] == 0.0
    assert s["unplanned_lifts"] == 1 and 0.035 < s["unplanned_lift_max_s"] < 0.07
    assert s["clean_walk"] is False


@pytest.mark.slow
def test_a_pushed_walk_succeeds_but_stumbles(plant_fmu_path, tmp_path, q0_perturbation):
    """TDE-iPIDESMC under a 20 N·s lateral push with 20 kg: walk_success, but both feet
    lift unplanned, one for over 0.1 s, so no clean_walk."""
    s = _walk(tmp_path, plant_fmu_path, q0_perturbation, PUSH)
    assert s["walk_success"] is True and s["extra_touchdowns"] == 0
    assert s["unplanned_lifts"] >= 2 and s["unplanned_lift_max_s"] > 0.1
    assert s["clean_walk"] is False


@pytest.mark.slow
def test_every_summary_key_of_a_walk_is_documented(plant_fmu_path, tmp_path):
    """Each key of the default walk's summary.json is named in docs/cosim.md's summary
    table or among docs/walking.md's extra keys (the stabiliser's)."""
    s = _walk(tmp_path, plant_fmu_path, 0.0)
    cosim = (ROOT / "docs" / "cosim.md").read_text(encoding="utf-8")
    table = cosim[cosim.index("## summary.json"):cosim.index("## Speed")]
    walking = (ROOT / "docs" / "walking.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"`([A-Za-z_0-9]+)`", table + walking))
    assert sorted(set(s) - documented) == []


@pytest.mark.slow
def test_stairs_walk_stays_off_the_joint_stops(plant_fmu_path, tmp_path, q0_perturbation):
    """Default stairs walk: every stair climbed, no time on a joint stop, every joint's
    walking reference at least 0.018 rad inside its limits, ankle pitch errors (joints 2
    and 9) under 3 deg, and a clean walk."""
    s = _walk(tmp_path, plant_fmu_path, q0_perturbation, 'terrain = "stairs"\n')
    assert s["status"] == "completed" and s["stairs_climbed"] == 4
    assert s["joint_limit_time_s"] == 0.0
    assert min(s["reference_margin_rad"]) >= 0.018
    assert max(s["max_error_rad"][1], s["max_error_rad"][8]) < math.radians(3.0)
    assert s["unplanned_lifts"] == 0 and s["clean_walk"] is True

"""Stumble metrics on synthetic recordings with known hops, bounces, drags, crouches, drift
and joint-stop time (orchestrator.exo.scenario.stumbles, walk_metrics)."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait import default_config, plan_gait
from orchestrator.exo.scenario.metrics import joint_limit_metrics
from orchestrator.exo.scenario.stumbles import (
    CLEAN_LANDING_M,
    MIN_LIFT_S,
    clean_walk,
    joint_limit_time,
    swing_windows,
)
from orchestrator.exo.scenario.walk_metrics import walk_metrics
from plant_fmu.params import ExoParams
from tests.walking.synthetic import W, recording_from_plan

# The plan of default_config(steps=4), dt = 1 ms: left swings (1.3, 1.94), (2.901, 3.541),
# (4.501, 5.141); right swings (2.1, 2.74), (3.701, 4.341), (5.301, 5.94) [s].


@pytest.fixture(scope="module")
def plan():
    return plan_gait(default_config(steps=4), ExoParams())


def _metrics(rec, plan):
    return walk_metrics(rec, plan, fallen=False, completed=True)


def _window(rec, t0, t1):
    return (rec["time"] >= t0 - 1e-9) & (rec["time"] < t1 - 1e-9)


def test_the_plan_itself_is_a_clean_walk(plan):
    """Feet loaded exactly as planned: no lift, no extra touchdown, full height, no drift,
    and with no time on a joint stop the walk is clean."""
    m = _metrics(recording_from_plan(plan), plan)
    assert m["unplanned_lifts"] == 0 and m["unplanned_lift_max_s"] == 0.0
    assert m["extra_touchdowns"] == 0
    assert m["min_pelvis_height_fraction"] == pytest.approx(1.0)
    assert m["lateral_drift_m"] == pytest.approx(0.0, abs=1e-12)
    assert clean_walk(m, 0.0) is True
    assert clean_walk(m, 0.001) is False  # a millisecond on a stop is not clean


def test_a_stance_foot_hop_is_an_unplanned_lift_and_a_short_one_is_not(plan):
    """The right (stance) foot off the ground for 0.06 s during the left swing is one
    unplanned lift of 0.06 s; 0.02 s (< MIN_LIFT_S) during the next left swing is none."""
    rec = recording_from_plan(plan)
    rec["plant.F_z_right"][_window(rec, 3.2, 3.26)] = 0.0
    rec["plant.F_z_right"][_window(rec, 4.8, 4.82)] = 0.0
    m = _metrics(rec, plan)
    assert m["unplanned_lifts"] == 1
    assert m["unplanned_lift_max_s"] == pytest.approx(0.06, abs=1e-9)
    assert m["steps_completed"] == 6 and m["walk_success"] is True
    assert clean_walk(m, 0.0) is False
    assert 0.02 < MIN_LIFT_S < 0.06


def test_a_bounce_after_landing_is_an_unplanned_lift_a_late_landing_is_not(plan):
    """The right foot lands at the planned 2.74 s and lifts again for 0.05 s: one unplanned
    lift. Landing 0.06 s late instead (clear until 2.80 s) lengthens its swing window."""
    bounce = recording_from_plan(plan)
    bounce["plant.F_z_right"][_window(bounce, 2.78, 2.83)] = 0.0
    m = _metrics(bounce, plan)
    assert m["unplanned_lifts"] == 1 and m["unplanned_lift_max_s"] == pytest.approx(0.05)
    late = recording_from_plan(plan)
    late["plant.F_z_right"][_window(late, 2.74, 2.80)] = 0.0
    m = _metrics(late, plan)
    assert m["unplanned_lifts"] == 0 and m["steps_completed"] == 6


def test_lifting_off_early_is_an_unplanned_lift(plan):
    """The left foot clear 0.04 s before its planned lift-off at 2.901 s: the 0.04 s
    outside its swing window are an unplanned lift."""
    rec = recording_from_plan(plan)
    rec["plant.F_z_left"][_window(rec, 2.861, 2.901)] = 0.0
    m = _metrics(rec, plan)
    assert m["unplanned_lifts"] == 1
    assert m["unplanned_lift_max_s"] == pytest.approx(0.04, abs=1e-9)


def test_swing_window_ends_at_the_measured_touchdown():
    """Each planned swing ends at the first touchdown after its lift-off (before the next
    lift-off), else at its planned touchdown."""
    swings = [(1.0, 1.6), (2.0, 2.6), (3.0, 3.6)]
    assert swing_windows(swings, [1.55, 2.65, 2.7]) == [(1.0, 1.55), (2.0, 2.65), (3.0, 3.6)]


def test_a_dragging_toe_is_no_swing_but_a_clear_foot_is(plan):
    """The left foot carrying 3 % of W through its second swing (unloaded, never clear) with
    the ankle lifted is no swing, so no touchdown and no success; at 0.5 % of W it is."""
    swing = (2.901, 3.541)
    drag = recording_from_plan(plan)
    drag["plant.F_z_left"][_window(drag, *swing)] = 0.03 * W
    m = _metrics(drag, plan)
    assert m["steps_completed"] == 5 and m["walk_success"] is False
    assert m["unplanned_lifts"] == 0 and clean_walk(m, 0.0) is False
    light = recording_from_plan(plan)
    light["plant.F_z_left"][_window(light, *swing)] = 0.005 * W
    assert _metrics(light, plan)["steps_completed"] == 6


def test_a_scuff_mid_swing_is_an_extra_touchdown_and_the_rest_an_unplanned_lift(plan):
    """The right foot loaded at 30 % of W for 0.03 s at 3.83 s of its swing (3.701-4.341 s,
    ankle 12 mm up, 29 mm still to rise): two touchdowns for one swing, and its clear time
    after the first touchdown (3.86-4.341 s) is an unplanned lift."""
    rec = recording_from_plan(plan)
    rec["plant.F_z_right"][_window(rec, 3.83, 3.86)] = 0.3 * W
    m = _metrics(rec, plan)
    assert m["steps_completed"] == 7 and m["extra_touchdowns"] == 1
    assert m["unplanned_lifts"] == 1
    assert m["unplanned_lift_max_s"] == pytest.approx(4.341 - 3.86, abs=1.5e-3)
    assert m["walk_success"] is True and clean_walk(m, 0.0) is False


def test_a_crouch_lowers_the_pelvis_height_fraction(plan):
    """The pelvis at 80 % of its planned height above the lower ankle for 0.5 s: the
    fraction is 0.80 and the walk is not clean; the world-z minimum drops accordingly."""
    rec = recording_from_plan(plan)
    on = _window(rec, 3.0, 3.5)
    low = np.minimum(rec["plant.ankle_right[3]"], rec["plant.ankle_left[3]"])
    rec["plant.pelvis_pos[3]"][on] = low[on] + 0.8 * (rec["plant.pelvis_pos[3]"][on] - low[on])
    m = _metrics(rec, plan)
    assert m["min_pelvis_height_fraction"] == pytest.approx(0.80)
    assert m["walk_success"] is True and clean_walk(m, 0.0) is False


def test_lateral_drift_is_the_pelvis_y_travel_beyond_the_plan(plan):
    """The pelvis drifting 7 cm to the left over the walk (a ramp on the planned path):
    lateral_drift_m = +0.07."""
    rec = recording_from_plan(plan)
    t = rec["time"]
    rec["plant.pelvis_pos[2]"] += 0.07 * (t - t[0]) / (t[-1] - t[0])
    assert _metrics(rec, plan)["lateral_drift_m"] == pytest.approx(0.07)


def test_landing_errors_against_aim_and_plan_agree_without_step_adjustment(plan):
    """Ankles 6 cm ahead of the plan: both landing keys are 6 cm, over the clean bound."""
    m = _metrics(recording_from_plan(plan, offset=(0.06, 0.0)), plan)
    assert m["landing_error_max_m"] == m["landing_error_plan_max_m"] == pytest.approx(0.06)
    assert m["landing_error_max_m"] > CLEAN_LANDING_M and clean_walk(m, 0.0) is False


def test_landing_error_is_measured_against_the_recorded_aim(plan):
    """Ankles 6 cm to the left of the plan and the stabiliser's recorded aim 5 cm to the
    left of it (an adjusted step): 1 cm from the aim, 6 cm from the plan."""
    rec = recording_from_plan(plan, offset=(0.0, 0.06))
    extra = [(f"stabilizer.aim_{s}[{i}]", float) for s in ("right", "left") for i in (1, 2)]
    aimed = np.zeros(len(rec), dtype=rec.dtype.descr + extra)
    for name in rec.dtype.names:
        aimed[name] = rec[name]
    for s in ("right", "left"):
        ank = plan.ankle_right if s == "right" else plan.ankle_left
        aimed[f"stabilizer.aim_{s}[1]"] = ank[:, 0]
        aimed[f"stabilizer.aim_{s}[2]"] = ank[:, 1] + 0.05
    m = _metrics(aimed, plan)
    assert m["landing_error_max_m"] == pytest.approx(0.01)
    assert m["landing_error_plan_max_m"] == pytest.approx(0.06)


def test_joint_limit_time_counts_the_union_of_stops_within_the_tolerance():
    """On a 1 ms grid joint 2 at q_max for 0.25 s and joint 5 beyond q_min for 0.1 s,
    overlapping by 0.05 s, give 0.30 s; joint 7 held 2 mrad inside its limit counts nothing,
    0.9 mrad inside counts."""
    p = ExoParams()
    t = np.arange(1000) * 1e-3
    q = np.zeros((1000, 10))
    q[100:350, 1] = p.q_max[1]
    q[300:400, 4] = p.q_min[4] - 5e-4
    q[500:600, 6] = p.q_max[6] - 2e-3
    assert joint_limit_time(t, q, p.q_min, p.q_max) == pytest.approx(0.30, abs=1e-9)
    q[500:520, 6] = p.q_max[6] - 0.9e-3
    assert joint_limit_time(t, q, p.q_min, p.q_max) == pytest.approx(0.32, abs=1e-9)


def test_joint_limit_metrics_read_the_recorded_angles_and_reference():
    """joint_limit_time_s from ``plant.q[i]``; reference_margin_rad per joint from
    ``reference.q_ref[i]`` (joint 2's reference 0.1 rad past q_max: -0.1; joint 1 at 0:
    its nearer limit); None without the exoskeleton's parameters."""
    p = ExoParams()
    names = [f"plant.q[{i}]" for i in range(1, 11)] + [f"reference.q_ref[{i}]"
                                                       for i in range(1, 11)]
    rec = np.zeros(200, dtype=[("time", float)] + [(n, float) for n in names])
    rec["time"] = np.arange(200) * 1e-3
    rec["plant.q[2]"][50:150] = p.q_max[1]
    rec["reference.q_ref[2]"][60] = p.q_max[1] + 0.1
    m = joint_limit_metrics(rec, 10, "q[{i}]", p)
    assert m["joint_limit_time_s"] == pytest.approx(0.1)
    assert m["reference_margin_rad"][1] == pytest.approx(-0.1)
    assert m["reference_margin_rad"][0] == pytest.approx(min(-p.q_min[0], p.q_max[0]))
    assert joint_limit_metrics(rec, 10, "q[{i}]", None) == {
        "joint_limit_time_s": None, "reference_margin_rad": None}


def test_clean_walk_is_none_without_a_plan():
    """No plan (foreign plant): walk_success is None and so is clean_walk."""
    rec = np.zeros(3, dtype=[("time", float)])
    assert clean_walk(walk_metrics(rec, None, fallen=False, completed=True), None) is None

"""Walking metrics measured from plant outputs: touchdown rule, distance, landing error."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait import default_config, plan_gait
from orchestrator.exo.scenario.walk_metrics import (
    LOADED_FRACTION,
    MIN_UNLOADED_S,
    UNLOADED_FRACTION,
    body_weight,
    touchdowns,
    walk_metrics,
)
from plant_fmu.params import ExoParams
from tests.walking.synthetic import W, recording_from_plan


def _signal(t, stretches, z_lift=0.05):
    """F_z = W outside the (t0, t1, lift) stretches, 0 inside; ankle z raised by lift."""
    F = np.full_like(t, W)
    z = np.full_like(t, 0.1)
    for t0, t1, lift in stretches:
        on = (t >= t0) & (t < t1)
        F[on] = 0.0
        z[on] = 0.1 + lift
    return F, z


def test_synthetic_foot_force_gives_exactly_the_known_touchdowns():
    """Two real swings count (at their first loaded sample); an unweighting without lift,
    a lifted stretch shorter than MIN_UNLOADED_S and 1-sample force dropouts do not."""
    t = np.arange(0.0, 5.0, 1e-3)
    F, z = _signal(t, [(0.2, 0.6, 0.0),           # unweighted, not lifted: no swing
                       (1.0, 1.5, 0.05),          # swing -> touchdown at 1.5
                       (2.0, 2.0 + MIN_UNLOADED_S - 0.01, 0.05),  # too short
                       (3.0, 3.4, 0.05)])         # swing -> touchdown at 3.4
    F[[2500, 2501, 4200]] = 0.0                   # contact chatter in stance
    tds = touchdowns(t, F, z, W, "left")
    assert [(d.side, round(d.t, 6)) for d in tds] == [("left", 1.5), ("left", 3.4)]


def test_touchdown_needs_the_load_threshold_not_just_contact():
    """A foot that comes back touching but carries < LOADED_FRACTION of W has not landed
    yet; the touchdown is where it first carries that much."""
    t = np.arange(0.0, 2.0, 1e-3)
    F, z = _signal(t, [(0.5, 1.0, 0.05)])
    light = (t >= 1.0) & (t < 1.2)
    F[light] = 0.5 * (UNLOADED_FRACTION + LOADED_FRACTION) * W
    (td,) = touchdowns(t, F, z, W)
    assert td.t == pytest.approx(1.2)


def test_body_weight_is_the_median_positive_total_force():
    """Airborne samples (0 N) do not pull the measured weight down."""
    assert body_weight(np.array([0.0, 0.0, 790.0, 800.0, 810.0])) == 800.0
    assert body_weight(np.zeros(5)) == 0.0


@pytest.fixture(scope="module")
def plan():
    return plan_gait(default_config(steps=4), ExoParams())


def test_a_recording_that_follows_the_plan_scores_every_swing(plan):
    """Feet loaded as planned: touchdowns = planned swings, zero landing and ZMP error,
    distance = planned distance, walk_success."""
    m = walk_metrics(recording_from_plan(plan), plan, fallen=False, completed=True)
    n = len(plan.footsteps) - 2
    assert m["steps_completed"] == m["steps_planned"] == n == 6
    assert m["landing_error_max_m"] < 1e-9 and m["zmp_error_rms_m"] < 1e-12
    assert m["distance_walked_m"] == pytest.approx(m["planned_distance_m"])
    assert m["planned_distance_m"] == pytest.approx(plan.footsteps[-1].x)
    assert m["walk_success"] is True


def test_landing_error_is_the_ankle_offset_from_the_plan(plan):
    """Every ankle 3 cm right and 4 cm ahead of the plan: landing errors are 5 cm."""
    m = walk_metrics(recording_from_plan(plan, offset=(0.04, -0.03)), plan, fallen=False,
                     completed=True)
    assert m["landing_error_rms_m"] == pytest.approx(0.05)
    assert m["landing_error_max_m"] == pytest.approx(0.05)


def test_a_walk_that_falls_or_misses_steps_is_no_success(plan):
    """Fallen, or a foot that never lifts (no swing measured), or too little distance."""
    rec = recording_from_plan(plan)
    assert walk_metrics(rec, plan, fallen=True, completed=False)["walk_success"] is False
    stuck = rec.copy()
    stuck["plant.F_z_left"] = W
    m = walk_metrics(stuck, plan, fallen=False, completed=True)
    assert m["steps_completed"] == 3 and m["walk_success"] is False
    short = rec.copy()
    short["plant.pelvis_pos[1]"] = 0.8 * rec["plant.pelvis_pos[1]"]
    assert walk_metrics(short, plan, fallen=False, completed=True)["walk_success"] is False


def test_no_plan_means_no_walking_keys():
    """Foreign plants (no gait plan) get None for every walking key."""
    rec = np.zeros(3, dtype=[("time", float)])
    assert set(walk_metrics(rec, None, fallen=False, completed=True).values()) == {None}

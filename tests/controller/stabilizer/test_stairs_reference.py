"""The walking reference on stairs keeps the plan's toe-down foot pitch: inside the joint
limits, and a planned sole tilt for the stabiliser's swing-sole levelling."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait import default_config, plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.reference import walking_reference
from plant_fmu.params import ExoParams


@pytest.fixture(scope="module")
def stairs():
    params = ExoParams()
    plan = plan_gait(default_config("stairs"), params)
    return params, plan, walking_reference(plan, params, StabilizerConfig())


def test_stairs_reference_stays_inside_every_joint_limit_with_a_margin(stairs):
    """Every joint of the default stairs reference stays at least 0.018 rad inside its
    limits (measured: 0.0217 rad for joint 2, 0.0328 rad for joint 9, the tightest; 0.41 rad
    over the limit for joint 2 when the foot pitch was dropped)."""
    params, _, ref = stairs
    lo, hi = np.asarray(params.q_min), np.asarray(params.q_max)
    margin = np.minimum(ref.q - lo, hi - ref.q).min(axis=0)
    assert margin.min() >= 0.018, np.round(margin, 4)


def test_planned_sole_tilt_is_the_plans_foot_pitch(stairs):
    """The sole tilt of the reference's joint angles (level pelvis, the estimator's
    convention) is the plan's toe-down pitch within 0.015 rad and its roll under 0.03 rad
    (the leg's roll turns part of the pitch into roll; measured 0.0097 and 0.022 rad), and
    0 for a foot the plan holds flat."""
    _, plan, ref = stairs
    fp = plan.foot_pitch
    assert np.count_nonzero(fp) > 1000
    for f in (0, 1):
        on = fp[:, f] != 0.0
        assert np.abs(ref.tilt[on, f, 0] - fp[on, f]).max() < 0.015
        assert np.abs(ref.tilt[on, f, 1]).max() < 0.03
        flat = fp[:, f] == 0.0
        assert np.abs(ref.tilt[flat, f]).max() < 1e-12


def test_a_flat_reference_plans_exactly_level_soles():
    """On flat ground the planned sole tilt is exactly 0 everywhere (levelling unchanged to
    the bit)."""
    params = ExoParams()
    ref = walking_reference(plan_gait(default_config(steps=2), params), params,
                            StabilizerConfig())
    assert np.count_nonzero(ref.tilt) == 0

"""Cart-table preview control and the walking reference built on it."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.config import GaitConfig
from controller.gait.planner import plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.preview import GRAVITY, preview_com
from controller.stabilizer.reference import walking_reference
from plant_fmu.params import ExoParams


def test_preview_com_zmp_tracks_a_smooth_reference():
    """The cart-table ZMP c - (z/g)c̈ of the preview CoM (c̈ by finite differences) follows a
    smooth lateral sway reference within 2 mm, after the first 0.5 s."""
    dt, z = 1e-3, 0.84
    t = np.arange(0.0, 8.0, dt)
    p = 0.1 * np.sin(2 * np.pi * t / 1.6) * np.clip(t - 1.0, 0.0, 1.0)
    c = preview_com(p[:, None], dt, z)[:, 0]
    zmp = c - z / GRAVITY * np.gradient(np.gradient(c, dt), dt)
    sel = (t > 0.5) & (t < 6.0)
    assert np.max(np.abs(zmp[sel] - p[sel])) < 2e-3


def test_preview_com_settles_on_a_held_reference():
    """After a step of the ZMP reference the CoM comes to rest on it (within 0.1 mm)."""
    dt = 1e-3
    t = np.arange(0.0, 6.0, dt)
    p = np.where(t > 1.0, 0.05, 0.0)[:, None]
    c = preview_com(p, dt, 0.8)
    assert c[-1, 0] == pytest.approx(0.05, abs=1e-4)
    assert abs(c[-1, 0] - c[-2, 0]) < 1e-7


@pytest.fixture(scope="module")
def reference():
    params = ExoParams()
    plan = plan_gait(GaitConfig(), params)
    return plan, walking_reference(plan, params, StabilizerConfig(replan_com=True))


def test_walking_reference_zmp_is_inside_the_support_polygon(reference):
    """The multi-mass ZMP (Eq. 7-8) of the corrected motion is inside the support polygon
    for every sample from 0.1 s on, with at least 1 cm margin."""
    plan, ref = reference
    sel = plan.t > 0.1
    assert np.all(ref.margin[sel] > 0.0)
    assert ref.margin[sel].min() > 0.01


def test_walking_reference_keeps_footprints_and_a_level_pelvis(reference):
    """The corrected joint angles put the ankles on the plan's ankle paths (nominal FK) and
    keep Eq. 2's level-pelvis/flat-feet relations."""
    from tests.controller.stabilizer.reference_stabilizer import ReferenceComEstimator
    plan, ref = reference
    est = ReferenceComEstimator(ExoParams())
    for k in range(0, plan.t.size, 997):
        _, a_left, R_pel = est.shape(ref.q[k])
        assert np.allclose(a_left, plan.ankle_left[k] - plan.ankle_right[k], atol=1e-9)
        assert np.allclose(R_pel, np.eye(3), atol=1e-9)
    q = ref.q
    assert np.allclose(q[:, 3], -q[:, 1] - q[:, 2], atol=1e-12)
    assert np.allclose(q[:, 8], -q[:, 6] - q[:, 7], atol=1e-12)

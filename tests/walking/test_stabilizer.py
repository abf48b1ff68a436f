"""The stabiliser law: ankle signs against DART, limits, robustness of re-anchoring."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.planner import plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import ANKLE_JOINTS, ANKLE_SIGN, Stabilizer
from plant_fmu.outputs import REAL_SLICES as S
from plant_fmu.params import ExoParams
from plant_fmu.plant import ExoPlant


@pytest.fixture(scope="module")
def setup():
    params = ExoParams()
    plan = plan_gait(None, params)
    return params, plan, walking_reference(plan, params, StabilizerConfig())


def _cop_shift(q0: np.ndarray, joint: int) -> np.ndarray:
    """Change of (right x, right y, left x, left y) CoP [m] 50 ms after +0.01 rad on
    ``joint``'s reference (the admittance's time scale, 1/(k·Kp) = 20 ms), standing under a
    stiff PD (1e4, 100) settled for 2 s."""
    plant = ExoPlant()
    plant.reset(q0)
    ref = q0.copy()
    before = None
    for k in range(2050):
        if k == 2000:
            ref[joint - 1] += 0.01
        y = plant.output_vector()
        plant.set_torques(1e4 * (ref - y[0:10]) - 100.0 * y[10:20])
        plant.advance(1e-3)
        if k == 1999:
            before = np.concatenate([y[S["cop_right"]], y[S["cop_left"]]])
    after = np.concatenate([plant.output_vector()[S["cop_right"]],
                            plant.output_vector()[S["cop_left"]]])
    return after - before


def test_ankle_signs_match_the_plant(setup):
    """ANKLE_SIGN says which way each ankle angle moves its foot's CoP; on DART a +0.01 rad
    step of every ankle reference moves that CoP by > 2 cm in the stated direction within
    50 ms."""
    _, _, ref = setup
    for foot, pair in enumerate(ANKLE_JOINTS):
        for axis, joint in enumerate(pair):
            d = _cop_shift(ref.q[0], joint)[2 * foot + axis]
            assert -ANKLE_SIGN[foot, axis] * d > 0.02, (joint, d)


def test_references_stay_inside_the_joint_limits_and_survive_unreachable_shifts(setup):
    """With absurd inputs (a footprint shifted far out of reach, extreme CoP errors) the
    stabiliser raises nothing and its joint references stay inside the joint limits."""
    params, _, ref = setup
    st = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    st.foot_shift[:] = [[0.15, 0.15], [-0.15, -0.15]]
    lo, hi = np.asarray(params.q_min), np.asarray(params.q_max)
    for k in range(2000, 2400):
        q = ref.q[k]
        q_ref, dq_ref, _ = st.step(k, q, np.array([0.2, -0.2, 0.0]), (900.0, 0.0),
                                   (np.array([5.0, 5.0]), np.array([-5.0, -5.0])))
        assert np.all(q_ref >= lo) and np.all(q_ref <= hi)
        assert np.all(np.isfinite(dq_ref))


def test_disabled_stabilizer_returns_the_reference(setup):
    """enabled = false returns the walking reference's own q, dq, ddq."""
    params, _, ref = setup
    st = Stabilizer(ref, params, StabilizerConfig(enabled=False), 1e-3)
    out = st.step(1234, ref.q[1234] + 0.1, np.zeros(3), (400.0, 400.0),
                  (np.zeros(2), np.zeros(2)))
    for a, b in zip(out, (ref.q[1234], ref.dq[1234], ref.ddq[1234])):
        assert np.array_equal(a, b)

"""The stabiliser law: ankle signs against DART, limits, robustness of re-anchoring."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.planner import plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import ANKLE_JOINTS, ANKLE_SIGN, HIP_JOINTS, Stabilizer
from plant_fmu.model import build_model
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


def _dart_joint_limits(params: ExoParams) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) position limits [rad] of joints 1…10 as the plant's DART model holds
    them (``joint_i``), read back from the skeleton."""
    skel = build_model(params, base="fixed").skeleton
    joints = [skel.getJoint(f"joint_{j}") for j in range(1, 11)]
    return (np.array([jt.getPositionLowerLimit(0) for jt in joints]),
            np.array([jt.getPositionUpperLimit(0) for jt in joints]))


def test_references_are_clipped_to_the_plants_joint_limits_under_unreachable_shifts(setup):
    """With absurd inputs (the right footprint shifted 0.15 m back and out, the left 0.15 m
    forward and out, extreme CoP errors, all load on the right foot) the stabiliser raises
    nothing, its
    reference before the final clip (walking reference + IK correction + ankle and hip
    offsets, from its state) leaves the joint limits of the plant's DART model on most
    samples (measured 391 of 400, joint 2 by up to 0.12 rad), and the returned reference is
    exactly that reference clipped to those limits."""
    params, _, ref = setup
    st = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    st.foot_shift[:] = [[-0.15, -0.15], [0.15, 0.15]]
    lo, hi = _dart_joint_limits(params)
    ankle = np.array([[j - 1 for j in pair] for pair in ANKLE_JOINTS]).ravel()
    hip = np.array([[j - 1 for j in pair] for pair in HIP_JOINTS]).ravel()
    outside, worst = 0, 0.0
    for k in range(2000, 2400):
        q_ref, dq_ref, _ = st.step(k, ref.q[k], np.array([0.2, -0.2, 0.0]), (900.0, 0.0),
                                   (np.array([5.0, 5.0]), np.array([-5.0, -5.0])))
        unclipped = ref.q[k] + st.ik_delta
        unclipped[ankle] += st.offset.ravel()
        unclipped[hip] += st.hip_offset.ravel()
        over = float(np.max(np.maximum(unclipped - hi, lo - unclipped)))
        outside += over > 0.0
        worst = max(worst, over)
        assert np.allclose(q_ref, np.clip(unclipped, lo, hi), rtol=0.0, atol=1e-12), k
        assert np.all(np.isfinite(dq_ref))
    assert outside >= 300 and worst > 0.05


def test_disabled_stabilizer_returns_the_reference(setup):
    """enabled = false returns the walking reference's own q, dq, ddq."""
    params, _, ref = setup
    st = Stabilizer(ref, params, StabilizerConfig(enabled=False), 1e-3)
    out = st.step(1234, ref.q[1234] + 0.1, np.zeros(3), (400.0, 400.0),
                  (np.zeros(2), np.zeros(2)))
    for a, b in zip(out, (ref.q[1234], ref.dq[1234], ref.ddq[1234])):
        assert np.array_equal(a, b)

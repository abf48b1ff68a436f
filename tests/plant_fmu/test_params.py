"""Properties of the parameter dataclass and the D-H chain (Table 1, Eq. 1-2)."""

import numpy as np
import pytest

from plant_fmu.errors import ParameterError
from plant_fmu.kinematics import body_frames_from_right_foot
from plant_fmu.params import ExoParams


def test_total_mass_is_person_plus_frame_plus_payload():
    """Winter's fractions cover the whole body: total = M + frame links + payload."""
    p = ExoParams(body_mass=80.0, payload_mass=12.0)
    frame = p.frame_pelvis_mass + 2 * (p.frame_thigh_mass + p.frame_shank_mass
                                       + p.frame_foot_mass)
    assert p.total_mass == pytest.approx(80.0 + 12.0 + frame, rel=1e-12)


def test_joint_heights_follow_winter():
    """Straight-leg hip height is 0.530 H and ankle height 0.039 H (REFERENCES §1)."""
    p = ExoParams(body_height=1.80)
    assert p.hip_height_straight == pytest.approx(0.530 * 1.80, rel=1e-12)
    assert p.l_fh == pytest.approx(0.039 * 1.80, rel=1e-12)


@pytest.mark.parametrize("key, value", [
    ("body_mass", -1.0), ("body_height", 0.0), ("payload_mass", -5.0),
    ("foot_width", float("nan")), ("friction", 0.0),
])
def test_bad_scalar_names_the_parameter(key, value):
    """A bad physical value raises ParameterError whose message names the key."""
    with pytest.raises(ParameterError, match=key):
        ExoParams(**{key: value})


def test_bad_joint_array_names_the_joint():
    """A torque limit <= 0 for joint 3 is reported as tau_max[3]."""
    tau = list(ExoParams().tau_max)
    tau[2] = 0.0
    with pytest.raises(ParameterError, match=r"tau_max\[3\]"):
        ExoParams(tau_max=tau)


def test_zero_posture_is_straight_and_vertical():
    """At q = 0 the hips are l_2 + l_3 above the ankles and l_1 apart, all frames level."""
    p = ExoParams()
    T = body_frames_from_right_foot(p, np.zeros(10))
    np.testing.assert_allclose(T[4, :3, 3], [0, 0, p.l_2 + p.l_3], atol=1e-12)
    np.testing.assert_allclose(T[6, :3, 3], [0, p.l_1, p.l_2 + p.l_3], atol=1e-12)
    np.testing.assert_allclose(T[10, :3, 3], [0, p.l_1, 0], atol=1e-12)
    np.testing.assert_allclose(T[:, :3, :3], np.broadcast_to(np.eye(3), (11, 3, 3)), atol=1e-12)


def test_eq2_constraints_keep_pelvis_level_and_feet_flat():
    """With q4=-q2-q3, q5=-q1, q9=-q7-q8, q10=-q6 (Eq. 2) pelvis and left foot stay level."""
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-0.5, 0.5, 10)
        q[3] = -q[1] - q[2]
        q[4] = -q[0]
        q[8] = -q[6] - q[7]
        q[9] = -q[5]
        T = body_frames_from_right_foot(ExoParams(), q)
        np.testing.assert_allclose(T[5, :3, :3], np.eye(3), atol=1e-12)
        np.testing.assert_allclose(T[10, :3, :3], np.eye(3), atol=1e-12)

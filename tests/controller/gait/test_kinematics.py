"""Leg IK (Eq. 2-3) and segment CoMs against the D-H chain of Table 1 (plant_fmu.kinematics)."""

from __future__ import annotations

import numpy as np
import pytest

from controller.errors import PlanningError
from controller.gait.kinematics import knee_positions, leg_ik, segment_coms
from plant_fmu.kinematics import body_frames_from_right_foot
from plant_fmu.params import ExoParams

P = ExoParams()


def _random_level_postures(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = np.zeros((n, 10))
    q[:, 0] = rng.uniform(-0.2, 0.2, n)
    q[:, 1] = rng.uniform(-0.3, 0.5, n)
    q[:, 2] = rng.uniform(-1.5, -0.2, n)
    q[:, 5] = rng.uniform(-0.2, 0.2, n)
    q[:, 6] = rng.uniform(-0.8, 0.3, n)
    q[:, 7] = rng.uniform(0.2, 1.5, n)
    q[:, 3], q[:, 4] = -q[:, 1] - q[:, 2], -q[:, 0]
    q[:, 8], q[:, 9] = -q[:, 6] - q[:, 7], -q[:, 5]
    return q


def test_eq2_postures_keep_pelvis_level_and_feet_flat():
    """Eq. (2) postures have a world-aligned pelvis and left foot in the D-H chain."""
    T = body_frames_from_right_foot(P, _random_level_postures(40))
    assert np.allclose(T[:, 5, :3, :3], np.eye(3), atol=1e-12)
    assert np.allclose(T[:, 10, :3, :3], np.eye(3), atol=1e-12)


def test_ik_of_fk_is_identity():
    """leg_ik(FK(q)) = q on random reachable level-pelvis postures."""
    q = _random_level_postures(200, seed=1)
    T = body_frames_from_right_foot(P, q)
    q_ik = leg_ik(P, T[:, 4, :3, 3], T[:, 7, :3, 3], T[:, 0, :3, 3], T[:, 9, :3, 3])
    assert np.max(np.abs(q_ik - q)) < 1e-10


def test_knees_match_dh_frame_origins():
    """Knee positions equal the origins of D-H frames 3 (right) and 8 (left)."""
    q = _random_level_postures(50, seed=2)
    T = body_frames_from_right_foot(P, q)
    k_r, k_l = knee_positions(P, q, T[:, 0, :3, 3], T[:, 7, :3, 3])
    assert np.allclose(k_r, T[:, 3, :3, 3], atol=1e-12)
    assert np.allclose(k_l, T[:, 8, :3, 3], atol=1e-12)


def test_segment_coms_match_dh_body_transforms():
    """Segment CoMs equal origin + R·com with R from the D-H frame after each joint.

    The right leg's D-H frames moving with its shank and thigh are frames 2 and 3 (frame
    i turns with joint i), whose origins are the ankle and the knee; the bodies' origins
    (params docstring) are the knee and the hip, i.e. frames 3 and 4.
    """
    q = _random_level_postures(60, seed=3)
    T = body_frames_from_right_foot(P, q)
    hip_mid = 0.5 * (T[:, 4, :3, 3] + T[:, 7, :3, 3])
    c = segment_coms(P, q, hip_mid, T[:, 0, :3, 3], T[:, 9, :3, 3])
    rot_origin = {"pelvis": (5, None), "right_thigh": (3, 4), "right_shank": (2, 3),
                  "right_foot": (0, 0), "left_thigh": (7, 7), "left_shank": (8, 8),
                  "left_foot": (10, 10)}
    for k, seg in enumerate(P.segments()):
        ir, io = rot_origin[seg.name]
        origin = hip_mid if io is None else T[:, io, :3, 3]
        ref = origin + T[:, ir, :3, :3] @ np.array(seg.com)
        assert np.allclose(c[:, k], ref, atol=1e-12), seg.name


def test_unreachable_target_names_time_leg_and_distance():
    """An ankle beyond the leg's reach raises PlanningError naming time, leg and distance."""
    hip_r, hip_l = np.array([[0, -0.11, 1.0]]), np.array([[0, 0.11, 1.0]])
    a_r, a_l = np.array([[0, -0.11, 0.05]]), np.array([[0, 0.11, 0.5]])
    with pytest.raises(PlanningError, match=r"t = 1\.2500 s: right ankle unreachable.*0\.09"):
        leg_ik(P, hip_r, hip_l, a_r, a_l, t=np.array([1.25]))


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(b):
    c, s = np.cos(b), np.sin(b)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def test_pitched_feet_ik_and_coms_match_dh_chain():
    """With toe-down foot pitches φ (q4 = -q2-q3-φ_r, q9 = -q7-q8+φ_l) the D-H chain, turned
    so that the right foot has the rotation R_x(q1) R_y(φ_r) R_x(-q1), has a level pelvis,
    leg_ik recovers q, foot_pitches recovers φ, and the segment CoMs match."""
    from controller.gait.kinematics import foot_pitches

    q = _random_level_postures(30, seed=5)
    rng = np.random.default_rng(6)
    phi_r, phi_l = rng.uniform(-0.5, 0.5, 30), rng.uniform(-0.5, 0.5, 30)
    q[:, 3] -= phi_r
    q[:, 8] += phi_l
    T = body_frames_from_right_foot(P, q)
    for k in range(30):
        R0 = _rx(q[k, 0]) @ _ry(phi_r[k]) @ _rx(-q[k, 0])
        pts = (R0 @ T[k, :, :3, 3].T).T
        rots = R0 @ T[k, :, :3, :3]
        assert np.allclose(rots[5], np.eye(3), atol=1e-12)  # pelvis level
        hip_mid = 0.5 * (pts[4] + pts[7])
        qk = leg_ik(P, pts[4], pts[7], pts[0], pts[9], pitch_right=phi_r[k],
                    pitch_left=phi_l[k])
        assert np.allclose(qk, q[k], atol=1e-10)
        assert np.allclose(foot_pitches(q[k]), (phi_r[k], phi_l[k]), atol=1e-12)
        c = segment_coms(P, q[k], hip_mid, pts[0], pts[9])
        rot_origin = {"pelvis": (5, None), "right_thigh": (3, 4), "right_shank": (2, 3),
                      "right_foot": (0, 0), "left_thigh": (7, 7), "left_shank": (8, 8),
                      "left_foot": (10, 10)}
        for i, seg in enumerate(P.segments()):
            ir, io = rot_origin[seg.name]
            origin = hip_mid if io is None else pts[io]
            assert np.allclose(c[i], origin + rots[ir] @ np.array(seg.com), atol=1e-12), seg.name

"""The DART model agrees with the D-H chain of Table 1 (Eq. 1) and with ExoParams."""

import numpy as np
import pytest

from plant_fmu.kinematics import BODY_OF_FRAME, body_frames_from_right_foot
from plant_fmu.model import LINK_MASS, build_model
from plant_fmu.params import ExoParams

# D-H frame i (0..10) -> the joint centre its origin sits on, as a DART body origin
ORIGIN_BODY = ("right_foot", "right_foot", "right_foot", "right_shank", "right_thigh",
               "right_thigh", "left_hip_link", "left_hip_link", "left_shank", "left_foot",
               "left_foot")


def _random_postures(p: ExoParams, n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    lo, hi = np.array(p.q_min), np.array(p.q_max)
    return lo + (hi - lo) * rng.random((n, 10))


def _dart_frames_from_right_foot(model, q):
    skel = model.skeleton
    pos = np.zeros(skel.getNumDofs())
    pos[model.dof_index] = q
    skel.setPositions(pos)
    T_rf_inv = np.linalg.inv(model.bodies["right_foot"].getWorldTransform().matrix())
    return {name: T_rf_inv @ b.getWorldTransform().matrix() for name, b in model.bodies.items()}


@pytest.mark.parametrize("base", ["floating", "fixed"])
def test_dh_chain_matches_dart_body_transforms(base):
    """On 50 random postures, every D-H frame's origin and body rotation equal DART's."""
    p = ExoParams()
    model = build_model(p, base=base)
    for q in _random_postures(p, 50, seed=1):
        T_dh = body_frames_from_right_foot(p, q)
        T_dart = _dart_frames_from_right_foot(model, q)
        for i in range(11):
            np.testing.assert_allclose(T_dh[i, :3, 3], T_dart[ORIGIN_BODY[i]][:3, 3],
                                       atol=1e-12, err_msg=f"origin of frame {i}")
            np.testing.assert_allclose(T_dh[i, :3, :3], T_dart[BODY_OF_FRAME[i]][:3, :3],
                                       atol=1e-12, err_msg=f"rotation of frame {i}")


def test_each_joint_turns_only_the_bodies_beyond_it():
    """Turning DART joint i alone moves exactly the D-H frames i..10 (numbering, Table 1)."""
    p = ExoParams()
    model = build_model(p)
    rest = _dart_frames_from_right_foot(model, np.zeros(10))
    for j in range(10):
        q = np.zeros(10)
        q[j] = 0.2
        T = _dart_frames_from_right_foot(model, q)
        moved = [i for i in range(11)
                 if not np.allclose(T[BODY_OF_FRAME[i]][:3, :3], rest[BODY_OF_FRAME[i]][:3, :3])]
        assert moved == list(range(j + 1, 11))


def test_mass_is_params_total_plus_light_links():
    """Skeleton mass = ExoParams.total_mass + the 4 light hip/ankle links."""
    p = ExoParams(payload_mass=7.0)
    model = build_model(p, base="fixed")
    assert model.skeleton.getMass() == pytest.approx(p.total_mass + 4 * LINK_MASS, rel=1e-12)


def test_armature_is_added_child_inertia_about_the_joint_axis():
    """ΔM = Σ_k J_k g_k g_kᵀ, g_k = J_ω(child_k)ᵀ a_k: armature k is inertia J_k about axis k."""
    p0 = ExoParams(armature=(0.0,) * 10)
    pa = ExoParams(armature=tuple(0.05 + 0.01 * k for k in range(10)))
    m0, ma = build_model(p0, base="fixed"), build_model(pa, base="fixed")
    q = _random_postures(p0, 1, seed=3)[0]
    for m in (m0, ma):
        pos = np.zeros(m.skeleton.getNumDofs())
        pos[m.dof_index] = q
        m.skeleton.setPositions(pos)
    dM = ma.skeleton.getMassMatrix() - m0.skeleton.getMassMatrix()
    expected = np.zeros_like(dM)
    for j in range(1, 11):
        joint = ma.skeleton.getJoint(f"joint_{j}")
        child = joint.getChildBodyNode()
        axis = child.getWorldTransform().rotation() @ joint.getAxis()
        g = np.zeros(dM.shape[0])
        deps = [child.getDependentGenCoordIndex(i)
                for i in range(child.getNumDependentGenCoords())]
        g[deps] = child.getAngularJacobian().T @ axis
        expected += pa.armature[j - 1] * np.outer(g, g)
    np.testing.assert_allclose(dM, expected, atol=1e-12)
    idx = ma.dof_index
    # the distal joints (ankle roll) feel exactly their own armature
    assert dM[idx[0], idx[0]] == pytest.approx(pa.armature[0], rel=1e-9)
    assert dM[idx[9], idx[9]] == pytest.approx(pa.armature[9], rel=1e-9)


def test_com_at_zero_posture_is_mass_weighted_segment_com():
    """DART's whole-body CoM equals Σ m_i c_i / Σ m_i from ExoParams at the zero posture."""
    p = ExoParams(payload_mass=10.0)
    model = build_model(p, base="fixed")
    half = p.l_1 / 2
    offsets = {"pelvis": (0, 0, 0)}
    for side, y in (("right", -half), ("left", half)):
        offsets[f"{side}_thigh"] = (0, y, 0)
        offsets[f"{side}_shank"] = (0, y, -p.l_2)
        offsets[f"{side}_foot"] = (0, y, -p.l_2 - p.l_3)
    num = np.zeros(3)
    mass = 0.0
    for s in p.segments():
        num += s.mass * (np.array(offsets[s.name]) + np.array(s.com))
        mass += s.mass
    for side, z in (("right", 0.0), ("left", 0.0), ("right", -p.l_2 - p.l_3),
                    ("left", -p.l_2 - p.l_3)):  # light hip and ankle links
        num += LINK_MASS * np.array([0.0, -half if side == "right" else half, z])
        mass += LINK_MASS
    np.testing.assert_allclose(model.skeleton.getCOM(), num / mass, atol=1e-12)

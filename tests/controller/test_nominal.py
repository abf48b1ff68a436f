"""Smallest joint inertia of the nominal model (sizing α), against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from controller import alpha_from_model, min_joint_inertia, swing_inertia
from controller.nominal import min_effective_inertia, swing_mass_matrix, tde_coupling_number
from plant_fmu.params import ExoParams

P = ExoParams()


def _foot_about_ankle(axis: str) -> float:
    """Foot box about the ankle's roll (x) or pitch (y) axis, parallel-axis theorem [kg·m²]."""
    f = P.foot("right")
    cx, cy, cz = f.com
    if axis == "x":
        return f.inertia[0] + f.mass * (cy**2 + cz**2)
    return f.inertia[1] + f.mass * (cx**2 + cz**2)


def test_ankle_inertias_match_parallel_axis_theorem():
    """Ankle roll/pitch M_ii = foot inertia about the ankle axis (posture-independent) + armature."""
    m = min_joint_inertia(P)
    assert m[0] == pytest.approx(_foot_about_ankle("x") + P.armature[0], rel=1e-12)
    assert m[9] == pytest.approx(_foot_about_ankle("x") + P.armature[9], rel=1e-12)
    assert m[1] == pytest.approx(_foot_about_ankle("y") + P.armature[1], rel=1e-12)


def test_straight_knee_inertia_matches_hand_computation():
    """Knee M_33 at q = 0: shank and foot about the knee pitch axis (parallel axis theorem)."""
    s, f = P.shank("right"), P.foot("right")
    shank = s.inertia[1] + s.mass * s.com[2] ** 2
    fx, _, fz = f.com
    foot = f.inertia[1] + f.mass * (fx**2 + (fz - P.l_3) ** 2)
    M = swing_inertia(P, np.zeros((1, 10)))[0]
    assert M[2] == pytest.approx(shank + foot, rel=1e-12)
    assert M[7] == pytest.approx(shank + foot, rel=1e-12)


def test_hip_pitch_of_folded_leg_matches_hand_computation():
    """Hip pitch M_44 with the knee flexed by θ: link CoMs at the law-of-cosines distances."""
    th = 1.2
    t, s, f = P.thigh("right"), P.shank("right"), P.foot("right")
    q = np.zeros((1, 10))
    q[0, 2], q[0, 7] = -th, th  # right knee flexion is negative (D-H convention)
    l2 = P.l_2
    thigh = t.inertia[1] + t.mass * t.com[2] ** 2

    def about_hip(seg, c):  # c = (x, z) of the CoM in the shank frame (origin knee)
        x, z = c  # shank frame turned by the knee angle: rotate then shift by the thigh
        xs = x * np.cos(th) + z * np.sin(th)
        zs = -x * np.sin(th) + z * np.cos(th) - l2
        return seg.inertia[1] + seg.mass * (xs**2 + zs**2)

    expected = thigh + about_hip(s, (0.0, s.com[2])) + about_hip(f, (f.com[0], f.com[2] - P.l_3))
    M = swing_inertia(P, q)[0]
    assert M[3] == pytest.approx(expected, rel=1e-12)
    assert M[6] == pytest.approx(expected, rel=1e-12)


def test_min_inertia_is_left_right_symmetric_and_below_every_sample():
    """Mirror legs give equal minima, and no random posture in the limits goes below them."""
    m = min_joint_inertia(P)
    np.testing.assert_allclose(m, m[::-1], rtol=1e-12)
    rng = np.random.default_rng(3)
    lo, hi = np.asarray(P.q_min), np.asarray(P.q_max)
    q = lo + (hi - lo) * rng.random((2000, 10))
    samples = np.diagonal(swing_mass_matrix(P, q), axis1=1, axis2=2)
    assert np.all(samples >= m * (1 - 0.02))  # grid minimum within 2 % of the true minimum


def test_swing_mass_matrix_diagonal_equals_parallel_axis_inertia():
    """The Jacobian-built M(q) is symmetric positive definite with diagonal = swing_inertia."""
    rng = np.random.default_rng(5)
    lo, hi = np.asarray(P.q_min), np.asarray(P.q_max)
    q = lo + (hi - lo) * rng.random((200, 10))
    M = swing_mass_matrix(P, q, armature="diagonal")
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), atol=1e-14)
    assert np.linalg.eigvalsh(M).min() > 0.0
    diag = np.diagonal(M, axis1=1, axis2=2) - np.asarray(P.armature)
    np.testing.assert_allclose(diag, swing_inertia(P, q), rtol=1e-12)
    assert np.all(M[:, :5, 5:] == 0.0)  # the legs do not couple with the pelvis fixed


def test_alpha_from_model_respects_single_joint_and_coupled_conditions():
    """α exceeds margin/(2 min M_ii) on every joint and the coupled κ = λmax(M⁻¹M̄) is < 2."""
    m_eff, m_ii = min_effective_inertia(P), min_joint_inertia(P)
    assert np.all(m_eff <= m_ii * (1 + 1e-12))
    alpha = alpha_from_model(P, margin=3.0)
    assert np.all(alpha >= 3.0 / (2.0 * m_ii))
    kappa = tde_coupling_number(P, alpha)
    assert kappa < 2.0
    # κ scales with M̄ = 1/α, and the single-joint rule alone (M̄ = min M_ii) is not enough
    assert tde_coupling_number(P, 2 * alpha) == pytest.approx(kappa / 2, rel=1e-9)
    assert tde_coupling_number(P, 1.0 / m_ii) > 2.0
    with pytest.raises(ValueError):
        alpha_from_model(P, margin=1.0)


def test_swing_mass_matrix_matches_dart_fixed_base_model():
    """M(q) equals DART's joint-space mass matrix of the fixed-base plant (pelvis welded).

    DART's light hip/ankle links (0.01 kg each, not in ExoParams) are the only difference.
    """
    from plant_fmu.model import build_model

    model = build_model(P, base="fixed")
    sk, idx = model.skeleton, model.dof_index
    rng = np.random.default_rng(11)
    lo, hi = np.asarray(P.q_min), np.asarray(P.q_max)
    q = lo + (hi - lo) * rng.random((20, 10))
    ours = swing_mass_matrix(P, q)
    for k in range(len(q)):
        pos = np.zeros(sk.getNumDofs())
        pos[idx] = q[k]
        sk.setPositions(pos)
        dart_M = sk.getMassMatrix()[np.ix_(idx, idx)]
        np.testing.assert_allclose(ours[k], dart_M, atol=0.01)  # [kg·m²]

"""Phase-dependent nominal inertia from the stance-constrained nominal model."""

from __future__ import annotations

import numpy as np
import pytest

from controller.errors import ConfigError
from controller.gait.planner import plan_gait
from controller.phase_alpha import (
    PhaseAlpha,
    _NominalModel,
    coupling_number,
    mobility,
    stance_mbar,
    support_weights,
)
from plant_fmu.params import ExoParams

# the walking tuning's swing values (controller/walking.toml), typed here as test data
MBAR_SWING = np.array([0.032, 0.038, 0.085, 0.251, 0.062, 0.064, 0.261, 0.085, 0.038, 0.033])


@pytest.fixture(scope="module")
def setup():
    params = ExoParams()
    plan = plan_gait(None, params)
    return params, plan, _NominalModel(params)


def _single(plan, foot):
    f = plan.stance_flags
    return np.flatnonzero(f[:, foot] & ~f[:, 1 - foot])


def _corners(params):
    return [np.array([x, y, -params.l_fh]) for x in (-params.l_fb, params.l_ff)
            for y in (-0.5 * params.foot_width, 0.5 * params.foot_width)]


def test_welded_ankle_pitch_inertia_is_the_parallel_axis_sum(setup):
    """With the right sole welded and every other joint locked, the right ankle pitch
    drives every body above it: (Λ⁻¹)_22 = Σ aᵀI_c a + m·d⊥² over those bodies
    (parallel-axis theorem on DART's body data, not its mass matrix)."""
    _, plan, model = setup
    q = plan.q[_single(plan, 0)[100]]
    Mc = np.linalg.inv(mobility(model, q, (0,)))
    skel = model.skel
    child = skel.getBodyNode("right_ankle_link")
    T = child.getWorldTransform()
    R, p = T.rotation(), T.translation()
    a = R @ np.asarray(child.getParentJoint().getAxis())
    total = 0.0
    for i in range(skel.getNumBodyNodes()):
        b = skel.getBodyNode(i)
        if b.getName() in ("right_foot", "right_ankle_link"):
            continue
        Rb = b.getWorldTransform().rotation()
        Ic = Rb @ np.asarray(b.getInertia().getMoment()) @ Rb.T
        r = np.asarray(b.getCOM()) - p
        d = r - (r @ a) * a
        total += a @ Ic @ a + b.getMass() * (d @ d)
    assert Mc[1, 1] == pytest.approx(total, rel=1e-9)
    assert total > 20.0  # the whole body about the ankle (m h² scale), not the foot's 0.1


def test_stance_mbar_meets_coupled_condition_on_unused_postures(setup):
    """Corner rule: max λ(M̄·Λ) ≤ 1.05 (stability bound 2) with the stance foot pinned at any
    sole corner, on single-support postures between the sizing samples."""
    params, plan, model = setup
    post = {f: plan.q[_single(plan, f)[::20]] for f in (0, 1)}
    mbar, _ = stance_mbar(params, post, MBAR_SWING, contact="corner")
    for foot in (0, 1):
        idx = _single(plan, foot)[10::97]
        L = [mobility(model, plan.q[k], (foot,), [c]) for k in idx for c in _corners(params)]
        mine = slice(0, 5) if foot == 0 else slice(5, 10)
        used = MBAR_SWING.copy()
        used[mine] = mbar[mine]
        assert coupling_number(used, L) <= 1.05


def test_welded_stance_values_break_the_condition_when_the_foot_rolls(setup):
    """The welded-sole stance values meet the condition with the sole welded but exceed the
    bound 2 once the foot is only pinned at a corner (why the default is the corner rule)."""
    params, plan, model = setup
    idx = _single(plan, 0)
    mbar, _ = stance_mbar(params, {0: plan.q[idx[::40]]}, MBAR_SWING, contact="welded")
    ks = idx[20::150]
    welded = [mobility(model, plan.q[k], (0,)) for k in ks]
    pinned = [mobility(model, plan.q[k], (0,), [c]) for k in ks for c in _corners(params)]
    assert coupling_number(mbar, welded) <= 1.05
    assert coupling_number(mbar, pinned) > 2.0
    assert mbar[1] > 20 * MBAR_SWING[1]  # ankle pitch: tens of times the swing value


def test_blended_mbar_meets_condition_in_double_support(setup):
    """In double support the blended M̄ keeps max λ(M̄·Λ) ≤ 1.05 with each foot pinned at a
    corner (16 corner pairs) on the plan's double-support postures."""
    params, plan, model = setup
    pa = PhaseAlpha.from_plan(plan, params, MBAR_SWING)
    f = plan.stance_flags
    ds = np.flatnonzero(f[:, 0] & f[:, 1])
    ds = ds[(plan.t[ds] > 1.5) & (plan.t[ds] < 10.0)][::23]
    cs = _corners(params)
    worst = 0.0
    for k in ds:
        L = [_two_pins(model, plan.q[k], c0, c1) for c0 in cs for c1 in cs]
        worst = max(worst, coupling_number(pa.mbar(int(k)), L))
    assert worst <= 1.05


def _two_pins(model, q, c0, c1):
    """Mobility with the right foot pinned at corner c0 and the left at c1."""
    model.set_q(q)
    Minv = np.linalg.inv(np.asarray(model.skel.getMassMatrix()))
    J = np.vstack([np.asarray(model.skel.getLinearJacobian(model.feet[0], c0)),
                   np.asarray(model.skel.getLinearJacobian(model.feet[1], c1))])
    A = J @ Minv
    Minv = Minv - A.T @ np.linalg.pinv(A @ J.T, rcond=1e-10) @ A
    return Minv[np.ix_(model.idx, model.idx)]


def test_support_weights_ramp_over_double_support():
    """Weights are 1/0 in single support, sum to 1 in double support, and change by at most
    1/(run length + 1) per sample (no jumps)."""
    f = np.zeros((30, 2), dtype=bool)
    f[:5] = True
    f[5:12, 0] = True
    f[12:16] = True
    f[16:25, 1] = True
    f[25:] = True
    w = support_weights(f)
    assert np.array_equal(w[5:12], np.tile([1.0, 0.0], (7, 1)))
    assert np.array_equal(w[16:25], np.tile([0.0, 1.0], (9, 1)))
    both = f[:, 0] & f[:, 1]
    assert np.allclose(w[both].sum(axis=1), 1.0)
    assert np.max(np.abs(np.diff(w, axis=0))) <= 1.0 / 5 + 1e-12  # the 4-sample run
    assert np.allclose(w[0], [0.5 + 0.5 / 6, 0.5 - 0.5 / 6])


def test_phase_alpha_rejects_bad_inputs(setup):
    """A wrong contact name or non-positive swing values raise ConfigError naming the key."""
    params, plan, _ = setup
    post = {0: plan.q[_single(plan, 0)[:1]]}
    with pytest.raises(ConfigError, match="contact"):
        stance_mbar(params, post, MBAR_SWING, contact="glued")
    with pytest.raises(ConfigError, match="mbar_swing"):
        stance_mbar(params, post, -MBAR_SWING)
    with pytest.raises(ConfigError, match="stance_flags"):
        support_weights(np.zeros((4, 3), dtype=bool))

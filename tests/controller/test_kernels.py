"""Compiled kernels (numba) against their numpy references, bit for bit, on random inputs.

The walk is chaotic (one unit in the last place of the CoM estimate changes the joint
angles by ~0.1 rad after 12 s), so "the same numbers" means the same bits: every kernel
here must equal the numpy code it replaces exactly (``np.array_equal``), not to a
tolerance. The BLAS emulation assumes numpy's OpenBLAS Haswell kernels, the ones selected
on this project's machines (``controller._jit``).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from controller._jit import fma, njit
from controller.errors import ControllerError
from controller.factory import make_controller
from controller.gait.kinematics import leg_ik
from controller.gait.planner import plan_gait
from controller.stabilizer import _kernels as K
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import MAX_IK_DELTA, Stabilizer
from plant_fmu.params import ExoParams

RNG_SEED = 20261217


@njit
def _fma_kernel(a: float, b: float, c: float) -> float:
    return fma(a, b, c)


@njit
def _gemm_kernel(A: np.ndarray, B: np.ndarray, transpose_b: bool) -> np.ndarray:
    out = np.empty(A.shape)
    K._gemm(A, B, out, transpose_b)
    return out


@njit
def _gemv_kernel(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    K._gemv3(A, x[0], x[1], x[2], out)
    return out


def test_fma_rounds_once():
    """fma(a, b, c) is a·b + c rounded once (exact rational arithmetic, then one rounding)."""
    rng = np.random.default_rng(RNG_SEED)
    for a, b, c in rng.standard_normal((2000, 3)):
        exact = float(Fraction(float(a)) * Fraction(float(b)) + Fraction(float(c)))
        assert _fma_kernel(float(a), float(b), float(c)) == exact


def test_blas_emulation_matches_numpy_matmul():
    """The scalar gemm (n = 3, 4, also with a transposed B) and 3 × 3 gemv give numpy's
    ``@`` bit for bit, with random entries and with exact zeros and ones among them."""
    rng = np.random.default_rng(RNG_SEED)
    for trial in range(500):
        for n in (3, 4):
            A, B = rng.standard_normal((2, n, n))
            if trial % 4 == 0:  # structured: zeros, ones (as in the D-H and frame matrices)
                A[rng.random((n, n)) < 0.4] = 0.0
                B[rng.random((n, n)) < 0.3] = 1.0
            assert np.array_equal(_gemm_kernel(A, B, False), A @ B)
            assert np.array_equal(_gemm_kernel(A, B, True), A @ B.T)
        A, x = rng.standard_normal((3, 3)), rng.standard_normal(3)
        assert np.array_equal(_gemv_kernel(A, x), A @ x)


def test_estimate_com_kernel_equals_numpy():
    """ComEstimator.estimate (compiled) equals estimate_numpy bit for bit, CoM and the
    foot rotations and foot-to-foot vector it leaves behind, on random postures, attitudes,
    anchors and weights (including both weights zero and negative loads)."""
    est = ComEstimator(ExoParams())
    ref = ComEstimator(ExoParams())
    rng = np.random.default_rng(RNG_SEED)
    for i in range(1000):
        q = rng.uniform(-1.5, 1.5, 10)
        rpy = rng.uniform(-0.5, 0.5, 3)
        a_r, a_l = rng.standard_normal((2, 3))
        w = (0.0, 0.0) if i % 5 == 0 else tuple(rng.uniform(-100.0, 800.0, 2))
        c = est.estimate(q, rpy, (a_r, a_l), w)
        c0 = ref.estimate_numpy(q, rpy, (a_r, a_l), w)
        assert np.array_equal(c, c0)
        assert np.array_equal(est.feet_vector, ref.feet_vector)
        assert all(np.array_equal(x, y) for x, y in zip(est.R_feet, ref.R_feet, strict=True))


def test_reanchor_ik_equals_leg_ik():
    """reanchor_ik gives leg_ik(shifted hip and feet + swing corrections) - q_ik clipped to
    ± MAX_IK_DELTA, bit for bit (corrections random, zero or -0.0), and reports an
    unreachable right / left ankle (1 / 2) leaving delta as it was."""
    p = ExoParams()
    rng = np.random.default_rng(RNG_SEED)
    half = np.array([0.0, 0.5 * p.l_1, 0.0])
    hits = 0
    for _ in range(2000):
        hip = np.array([0.0, 0.0, rng.uniform(0.6, 0.95)])
        hs = rng.uniform(-0.1, 0.1, 2)
        a_r = np.array([rng.uniform(-0.3, 0.3), -half[1] + rng.uniform(-0.1, 0.1), 0.0])
        a_l = np.array([rng.uniform(-0.3, 0.3), half[1] + rng.uniform(-0.1, 0.1), 0.0])
        sh = rng.uniform(-0.15, 0.15, (2, 2))
        sc = rng.uniform(-0.08, 0.08, (2, 3)) * rng.choice([0.0, -0.0, 1.0], (2, 3))
        q_ik = rng.uniform(-1.0, 1.0, 10)
        delta = np.full(10, 7.0)
        status = K.reanchor_ik(hip, hs, half, a_r, a_l, sh, sc, p.l_2, p.l_3, q_ik,
                               MAX_IK_DELTA, delta)
        hs3 = np.append(hs, 0.0)
        try:
            q1 = leg_ik(p, hip + hs3 - half, hip + hs3 + half,
                        a_r + np.append(sh[0], 0.0) + sc[0], a_l + np.append(sh[1], 0.0) + sc[1])
        except Exception as exc:  # noqa: BLE001 - PlanningError: out of reach
            assert status in (1, 2), exc
            assert ("right" in str(exc)) == (status == 1)
            assert np.all(delta == 7.0)
            continue
        hits += 1
        assert status == 0
        assert np.array_equal(delta, np.clip(q1 - q_ik, -MAX_IK_DELTA, MAX_IK_DELTA))
    assert hits > 500


@pytest.fixture(scope="module")
def reference():
    params = ExoParams()
    return params, walking_reference(plan_gait(None, params), params, StabilizerConfig())


STEP_CONFIGS = {
    "default": StabilizerConfig(),  # DCM gains, swing correction, settling, re-anchoring
    "pelvis-levelling": StabilizerConfig(T_pelvis=0.2),
    "no-reanchor-no-level": StabilizerConfig(reanchor=False, T_level=0.0),
    "swing-only": StabilizerConfig(reanchor=False, T_swing=0.05),
    "no-swing-no-settle": StabilizerConfig(T_swing=0.0, T_settle=0.0),
    "settle-no-swing": StabilizerConfig(T_swing=0.0, T_settle=0.02),
    "fixed-K1-K2": StabilizerConfig(K1=1.0, K2=0.3),
    "dcm-k0": StabilizerConfig(dcm_gain=0.0, max_swing_correction=0.01),
    "nothing": StabilizerConfig(reanchor=False, T_swing=0.0, T_level=0.0),
}


def _measurements(ref, k, rng):
    """Measurements around the reference at sample ``k``: loads from the planned stance
    (swing foot unloaded) with random flips and dips below f_min, so that single support
    with the swing correction, touchdowns, double-support settling and unloaded-foot
    levelling all happen; random posture, attitude and CoP noise."""
    q = ref.q[k] + rng.normal(0.0, 0.02, 10)
    rpy = rng.normal(0.0, 0.05, 3)
    stance = ref.plan.stance_flags[k]
    F = np.where(stance, rng.uniform(100.0, 900.0, 2), rng.uniform(0.0, 40.0, 2))
    flip = rng.random(2) < 0.03
    F = np.where(flip, 900.0 - F, F)
    cop = (ref.plan.ankle_right[k, :2] + rng.normal(0.0, 0.03, 2),
           ref.plan.ankle_left[k, :2] + rng.normal(0.0, 0.03, 2))
    return q, rpy, (float(F[0]), float(F[1])), cop


STATE = ("offset", "hip_offset", "foot_shift", "hip_shift", "swing_corr", "com", "dcom",
         "zmp_target", "_ik_delta", "_loaded", "_newest", "K1", "K2")


@pytest.mark.parametrize("name", list(STEP_CONFIGS))
def test_stabilizer_step_kernel_equals_step_numpy(reference, name):
    """Stabilizer.step (one compiled kernel) and step_numpy, fed the same random sequence
    of measurements around the walking reference at every sample of the default walk
    (start, 10 steps, stop; loads following the planned stance with random flips, so
    touchdowns, settling, re-anchoring, the swing-foot correction and unloaded-foot levelling
    all happen), give the same references and the same state, bit for bit, at every
    sample."""
    params, ref = reference
    cfg = STEP_CONFIGS[name]
    fast = Stabilizer(ref, params, cfg, 1e-3)
    slow = Stabilizer(ref, params, cfg, 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(ref.t.size):
        args = (k, *_measurements(ref, k, rng))
        a = fast.step(*args)
        b = slow.step_numpy(*args)
        for x, y in zip(a, b, strict=True):
            assert np.array_equal(x, y), k
        for attr in STATE:
            assert np.array_equal(getattr(fast, attr), getattr(slow, attr)), (k, attr)
        est_f, est_s = fast._est, slow._est
        for attr in ("pelvis_model", "a_left_model", "R_model", "feet_vector"):
            assert np.array_equal(getattr(est_f, attr), getattr(est_s, attr)), (k, attr)
    assert np.any(fast.foot_shift != 0.0) == cfg.reanchor
    if cfg.T_swing > 0.0:
        assert np.any(fast.swing_corr != 0.0)
    if cfg.reanchor:
        assert fast._newest >= 0


def test_stabilizer_step_numpy_then_step_continues_the_same(reference):
    """Mixing the two paths on one stabiliser (numpy steps, then compiled ones) continues
    exactly like a stabiliser that ran numpy steps throughout."""
    params, ref = reference
    mixed = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    slow = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(2000, 2600):
        args = (k, *_measurements(ref, k, rng))
        a = (mixed.step_numpy if k < 2200 or 2400 <= k < 2450 else mixed.step)(*args)
        b = slow.step_numpy(*args)
        assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True)), k
        assert all(np.array_equal(getattr(mixed, n), getattr(slow, n)) for n in STATE), k


@pytest.mark.parametrize("law", ["pid", "tde-ipid", "tde-ipidesmc"])
@pytest.mark.parametrize("eps_steps", [1, 3])
def test_law_kernels_equal_step_numpy(law, eps_steps):
    """Each control law's compiled step equals step_numpy bit for bit (torque, integral,
    F̂, sliding variable) over random samples that saturate the torque and trigger the
    anti-windup."""
    ov: dict = {}
    if law != "pid":
        ov["eps_steps"] = eps_steps
    fast = make_controller(law, dt=1e-3, overrides=ov, params=ExoParams())
    slow = make_controller(law, dt=1e-3, overrides=ov, params=ExoParams())
    rng = np.random.default_rng(RNG_SEED + eps_steps)
    scale = np.array([[0.05], [1.0], [50.0], [0.05], [1.0], [50.0]])
    tau_max = np.asarray(slow.config.tau_max)
    saturated = 0
    for k in range(3000):
        x = rng.standard_normal((6, 10)) * scale * (20.0 if k % 300 < 20 else 1.0)
        u = fast.step(k * 1e-3, *x)
        u0 = slow.step_numpy(k * 1e-3, *x)
        assert np.array_equal(u, u0), k
        saturated += int(np.any(np.abs(u0) == tau_max))
        assert np.array_equal(fast.integral, slow.integral), k
        if law != "pid":
            assert np.array_equal(fast.F_hat, slow.F_hat), k
        if law == "tde-ipidesmc":
            assert np.array_equal(fast.s, slow.s), k
    assert saturated > 50  # saturation (and so the anti-windup) was exercised


def test_law_kernel_falls_back_to_the_numpy_errors():
    """A non-finite input or an input of the wrong shape gives the numpy path's error, and
    lists (not float64 arrays) still work, through step_numpy."""
    law = make_controller("tde-ipidesmc", dt=1e-3)
    z = np.zeros(10)
    bad = z.copy()
    bad[3] = np.nan
    with pytest.raises(ControllerError, match=r"dy\[4\]") as info:
        law.step(0.0, z, bad, z, z, z, z)
    assert info.value.joint == 4
    with pytest.raises(ControllerError, match="shape"):
        law.step(0.0, z, z, z, z, z, np.zeros(9))
    u = law.step(0.0, [0.0] * 10, z, z, [0.01] * 10, z, z)
    assert u.shape == (10,) and np.all(np.isfinite(u))

"""The compiled stabiliser and CoM estimate against their numpy oracle
(``tests/controller/stabilizer/reference_stabilizer.py``), to a stated tolerance.

The kernels write numpy's sums in the order numpy's OpenBLAS *Haswell* kernels use
(``controller._jit``), so on a machine that runs those kernels they agree bit for bit.
Another BLAS kernel (SkylakeX, Zen …) or numba compiling for another CPU rounds
differently, by a few units in the last place. The tests here therefore assert what holds
on any CPU:

- a matrix product or a kernel's output is within the rounding bound of a dot product
  (``2·n·eps·(|A|·|B|)``) of the exact product;
- one stabiliser step, from the same state and measurements, gives references and state
  within ``RTOL = 1e-12`` of the oracle's, relative to ``max(1, ‖x‖∞)`` of each array (so
  1e-12 rad or m on quantities of order one); the walk's bits may then differ, which is
  why walk-level claims are tested with measured margins, not bit for bit
  (``tests/walking``).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from controller._jit import fma, njit
from controller.errors import PlanningError
from controller.gait import default_config
from controller.gait.kinematics import leg_ik
from controller.gait.planner import plan_gait
from controller.stabilizer import _kernels as K
from controller.stabilizer._linalg import gemm, gemv3
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import MAX_IK_DELTA, Stabilizer
from plant_fmu.params import ExoParams
from tests.controller.stabilizer.reference_stabilizer import (
    ReferenceComEstimator,
    ReferenceStabilizer,
)
from tests.controller.tolerance import EPS, RNG_SEED, assert_close, assert_matmul_close


@njit
def _fma_kernel(a: float, b: float, c: float) -> float:
    return fma(a, b, c)


@njit
def _gemm_kernel(A: np.ndarray, B: np.ndarray, transpose_b: bool) -> np.ndarray:
    out = np.empty(A.shape)
    gemm(A, B, out, transpose_b)
    return out


@njit
def _gemv_kernel(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    out = np.empty(3)
    gemv3(A, x[0], x[1], x[2], out)
    return out


def test_fma_rounds_once():
    """fma(a, b, c) is a·b + c rounded once (exact rational arithmetic, then one rounding)."""
    rng = np.random.default_rng(RNG_SEED)
    for a, b, c in rng.standard_normal((2000, 3)):
        exact = float(Fraction(float(a)) * Fraction(float(b)) + Fraction(float(c)))
        assert _fma_kernel(float(a), float(b), float(c)) == exact


def test_blas_emulation_is_a_correctly_rounded_matmul():
    """The scalar gemm (n = 3, 4, also with a transposed B) and the 3 × 3 gemv are within
    the rounding bound of the exact (rational) product, as numpy's ``@`` is, with random
    entries and with exact zeros and ones among them (as in the D-H and frame matrices)."""
    rng = np.random.default_rng(RNG_SEED)
    for trial in range(200):
        for n in (3, 4):
            A, B = rng.standard_normal((2, n, n))
            if trial % 4 == 0:
                A[rng.random((n, n)) < 0.4] = 0.0
                B[rng.random((n, n)) < 0.3] = 1.0
            assert_matmul_close(_gemm_kernel(A, B, False), A, B)
            assert_matmul_close(_gemm_kernel(A, B, True), A, B.T)
            assert_matmul_close(A @ B, A, B)
        A, x = rng.standard_normal((3, 3)), rng.standard_normal(3)
        assert_matmul_close(_gemv_kernel(A, x), A, x)
        assert_close(_gemv_kernel(A, x), A @ x, trial, rtol=8 * EPS)


def test_estimate_com_kernel_equals_numpy():
    """ComEstimator.estimate (compiled) equals the numpy oracle within RTOL, CoM and the
    foot rotations and foot-to-foot vector it leaves behind, on random postures, attitudes,
    anchors and weights (including both weights zero and negative loads)."""
    est = ComEstimator(ExoParams())
    ref = ReferenceComEstimator(ExoParams())
    rng = np.random.default_rng(RNG_SEED)
    for i in range(1000):
        q = rng.uniform(-1.5, 1.5, 10)
        rpy = rng.uniform(-0.5, 0.5, 3)
        a_r, a_l = rng.standard_normal((2, 3))
        w = (0.0, 0.0) if i % 5 == 0 else tuple(rng.uniform(-100.0, 800.0, 2))
        c = est.estimate(q, rpy, (a_r, a_l), w)
        c0 = ref.estimate(q, rpy, (a_r, a_l), w)
        assert_close(c, c0, (i, "com"))
        assert_close(est.feet_vector, ref.feet_vector, (i, "feet_vector"))
        for x, y in zip(est.R_feet, ref.R_feet, strict=True):
            assert_close(x, y, (i, "R_feet"))


def test_reanchor_ik_equals_leg_ik():
    """reanchor_ik gives leg_ik(shifted hip and feet + swing corrections) - q_ik clipped to
    ± MAX_IK_DELTA within RTOL (corrections random, zero or -0.0), and reports an
    unreachable right / left ankle (1 / 2) leaving delta as it was."""
    p = ExoParams()
    rng = np.random.default_rng(RNG_SEED)
    half = np.array([0.0, 0.5 * p.l_1, 0.0])
    hits = 0
    for i in range(2000):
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
        except PlanningError as exc:  # out of reach
            assert status in (1, 2), exc
            assert ("right" in str(exc)) == (status == 1)
            assert np.all(delta == 7.0)
            continue
        hits += 1
        assert status == 0, i
        assert_close(delta, np.clip(q1 - q_ik, -MAX_IK_DELTA, MAX_IK_DELTA), i)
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
    # contact handover: the stance loads (100-900 N) fall inside the 200-500 N band often,
    # flipped swing loads (860-900 N) are early touchdowns that are held
    "contact-handover": StabilizerConfig(contact_handover=True, contact_on=500.0,
                                         contact_off=200.0),
    "contact-handover-pelvis": StabilizerConfig(contact_handover=True, T_pelvis=0.2),
    # foot-force difference control: the random loads' difference error drives the
    # height difference to its bound at times (so the clip is exercised too)
    "force-difference": StabilizerConfig(force_difference=True, T_force_filter=0.01),
    "force-difference-unfiltered": StabilizerConfig(force_difference=True, k_force=1e-3,
                                                    max_force_offset=0.005),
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


STATE = ("offset", "hip_offset", "foot_shift", "hip_shift", "swing_corr", "dcom", "dz_force",
         "f_lp")
"""The stabiliser's continuous state, compared after each step (same names on both)."""


def _compare(fast: Stabilizer, slow: ReferenceStabilizer, a, b, k: int) -> None:
    """The references ``a`` and ``b`` of one step and the state both stabilisers hold after
    it agree within RTOL (the discrete state exactly)."""
    for name, x, y in zip(("q_ref", "dq_ref", "ddq_ref"), a, b, strict=True):
        assert_close(x, y, (k, name))
    for attr in (*STATE, "com", "zmp_target", "K1", "K2"):
        assert_close(getattr(fast, attr), getattr(slow, attr), (k, attr))
    assert_close(fast.ik_delta, slow._ik_delta, (k, "ik_delta"))
    assert np.array_equal(fast.loaded, slow._loaded) and fast.newest == slow._newest, k
    assert np.array_equal(fast.contact, slow.contact), k
    est = slow._est
    assert_close(fast.feet_vector, est.feet_vector, (k, "feet_vector"))
    assert_close(fast.R_feet, np.stack(est.R_feet), (k, "R_feet"))
    assert_close(K.STATE.view(fast._st, "pelvis_model"), est.pelvis_model, (k, "pelvis"))
    assert_close(fast._work[10][:3, 3], est.a_left_model, (k, "a_left_model"))
    assert_close(fast._work[5][:3, :3], est.R_model, (k, "R_model"))


def _sync(fast: Stabilizer, slow: ReferenceStabilizer) -> None:
    """Give ``fast`` the state of ``slow`` (written into its packed state vector), so that
    each step is compared from the same state."""
    est = slow._est
    K.STATE.pack(fast._st, **{a: getattr(slow, a) for a in STATE}, ik_delta=slow._ik_delta,
                 loaded=slow._loaded, newest=slow._newest, feet_vector=est.feet_vector,
                 R_feet=np.stack(est.R_feet), pelvis_model=est.pelvis_model,
                 has_c_last=slow._c_last is not None, contact=slow.contact,
                 c_last=0.0 if slow._c_last is None else slow._c_last)


def _step_against_oracle(ref, params: ExoParams, cfg: StabilizerConfig
                         ) -> ReferenceStabilizer:
    """Step the kernel and the oracle through every sample of ``ref`` with the same random
    measurements, comparing and re-syncing after each step; returns the oracle."""
    fast = Stabilizer(ref, params, cfg, 1e-3)
    slow = ReferenceStabilizer(ref, params, cfg, 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(ref.t.size):
        args = (k, *_measurements(ref, k, rng))
        _compare(fast, slow, fast.step(*args), slow.step(*args), k)
        _sync(fast, slow)
    return slow


@pytest.mark.parametrize("name", list(STEP_CONFIGS))
def test_stabilizer_step_kernel_equals_the_numpy_oracle(reference, name):
    """Stabilizer.step (one compiled kernel) and the numpy oracle, from the same state and
    fed the same random measurements around the walking reference at every sample of the
    default walk (start, 10 steps, stop; loads following the planned stance with random
    flips, so touchdowns, settling, re-anchoring, the swing-foot correction and
    unloaded-foot levelling all happen; with contact handover the hysteresis contact state
    and held early touchdowns), give the same references and state within RTOL at every
    sample, and the same discrete state (loaded feet, newest foot, contact)."""
    params, ref = reference
    cfg = STEP_CONFIGS[name]
    slow = _step_against_oracle(ref, params, cfg)
    assert np.any(slow.foot_shift != 0.0) == cfg.reanchor
    if cfg.T_swing > 0.0:
        assert np.any(slow.swing_corr != 0.0)
    if cfg.reanchor:
        assert slow._newest >= 0


def test_stabilizer_kernel_follows_the_oracle_without_resynchronising(reference):
    """Over 600 steps of touchdowns and re-anchoring with no re-synchronisation, the
    compiled stabiliser stays within RTOL of the numpy oracle (the per-step differences of
    a few ulps do not grow past it on this stretch of measurements)."""
    params, ref = reference
    fast = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    slow = ReferenceStabilizer(ref, params, StabilizerConfig(), 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(2000, 2600):
        args = (k, *_measurements(ref, k, rng))
        _compare(fast, slow, fast.step(*args), slow.step(*args), k)


def test_stabilizer_state_after_reset_and_deepcopy(reference):
    """reset() gives the oracle's initial state (zero offsets and shifts, both feet loaded,
    no touchdown yet, the reference's first CoM and ZMP), and a deep copy of a stabiliser
    continues exactly as the original (its whole state is in its arrays)."""
    import copy

    params, ref = reference
    fast = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    slow = ReferenceStabilizer(ref, params, StabilizerConfig(), 1e-3)
    for attr in (*STATE, "com", "zmp_target"):
        assert np.array_equal(getattr(fast, attr), getattr(slow, attr)), attr
    assert fast.newest == -1 and fast.loaded.all()
    rng = np.random.default_rng(RNG_SEED)
    for k in range(2000, 2300):
        fast.step(k, *_measurements(ref, k, rng))
    twin = copy.deepcopy(fast)
    for k in range(2300, 2400):
        args = (k, *_measurements(ref, k, rng))
        for x, y in zip(fast.step(*args), twin.step(*args), strict=True):
            assert np.array_equal(x, y), k
    fast.reset()
    assert not fast.offset.any() and not fast.foot_shift.any() and fast.newest == -1


@pytest.mark.parametrize("terrain", ["stairs", "stairs_down"])
def test_stabilizer_step_kernel_equals_the_numpy_oracle_on_stairs(terrain):
    """The same comparison on the default stairs references. Going up the swing feet are
    planned toe-down, so unloaded-foot levelling drives the sole to a non-zero planned tilt;
    going down the rear foot also rolls onto its toe in double support (heel-off), where a
    loaded foot's pitch keeps the planned tilt instead of steering its CoP."""
    params = ExoParams()
    plan = plan_gait(default_config(terrain), params)
    ref = walking_reference(plan, params, StabilizerConfig())
    assert np.count_nonzero(ref.tilt) > 0
    heel_off = plan.stance_flags.all(axis=1)[:, None] & (np.abs(ref.tilt[:, :, 0]) > 1e-3)
    assert (np.count_nonzero(heel_off) > 0) == (terrain == "stairs_down")
    _step_against_oracle(ref, params, StabilizerConfig())

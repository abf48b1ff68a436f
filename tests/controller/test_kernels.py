"""Compiled kernels (numba) against their numpy references, to a stated tolerance, on
random inputs.

The kernels write numpy's sums in the order numpy's OpenBLAS *Haswell* kernels use
(``controller._jit``), so on a machine that runs those kernels they agree bit for bit.
Another BLAS kernel (SkylakeX, Zen …) or numba compiling for another CPU rounds
differently, by a few units in the last place. The tests here therefore assert what holds
on any CPU:

- a matrix product or a kernel's output is within the rounding bound of a dot product
  (``4·n·eps·(|A|·|B|)``) of numpy's;
- one stabiliser step, from the same state and measurements, gives references and state
  within ``RTOL = 1e-12`` of ``step_numpy``'s, relative to ``max(1, ‖x‖∞)`` of each
  array (so 1e-12 rad or m on quantities of order one); the walk's bits may then differ,
  which is why walk-level claims are tested with measured margins, not bit for bit
  (``tests/walking``).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from controller._jit import fma, njit
from controller.errors import ControllerError, PlanningError
from controller.factory import make_config, make_controller
from controller.gait.kinematics import leg_ik
from controller.gait.planner import plan_gait
from controller.stabilizer import _kernels as K
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import MAX_IK_DELTA, Stabilizer
from plant_fmu.params import ExoParams
from tests.controller.reference_laws import ReferenceLaw

RNG_SEED = 20261217
RTOL = 1e-12
"""Tolerance of one step of a kernel against its numpy reference [-], relative to
``max(1, ‖x‖∞)`` of the compared array."""
EPS = np.finfo(float).eps


def assert_close(a, b, what: object = "", rtol: float = RTOL) -> None:
    """``a`` equals ``b`` within ``rtol · max(1, ‖b‖∞)`` everywhere (same shape, same
    non-finite entries); a failure names ``what`` and the largest deviation, in one line."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (what, a.shape, b.shape)
    fin = np.isfinite(b)
    assert np.array_equal(np.isfinite(a), fin) and np.array_equal(a[~fin], b[~fin]), what
    if not fin.any():
        return
    scale = max(1.0, float(np.max(np.abs(b[fin]))))
    dev = float(np.max(np.abs(a[fin] - b[fin])))
    assert dev <= rtol * scale, f"{what}: deviation {dev:.3g} > {rtol:g} x {scale:.3g}"


def assert_matmul_close(got, A, B) -> None:
    """``got`` is ``A @ B`` to the rounding bound of an n-term dot product in any order:
    ``|got - exact| ≤ 2·n·eps·(|A|·|B|)`` with the exact product in rational arithmetic
    (the bound holds for every summation order and with or without fused multiply-adds)."""
    A, B = np.atleast_2d(A), np.asarray(B)
    B2 = B if B.ndim == 2 else B[:, None]
    exact = np.array([[float(sum(Fraction(float(A[i, m])) * Fraction(float(B2[m, j]))
                                 for m in range(A.shape[1])))
                       for j in range(B2.shape[1])] for i in range(A.shape[0])])
    bound = 2 * A.shape[1] * EPS * (np.abs(A) @ np.abs(B2))
    got2 = np.asarray(got).reshape(exact.shape)
    assert np.all(np.abs(got2 - exact) <= bound), np.max(np.abs(got2 - exact) - bound)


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
    """ComEstimator.estimate (compiled) equals estimate_numpy within RTOL, CoM and the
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
"""The stabiliser's state and outputs compared after each step."""
EST_STATE = ("pelvis_model", "feet_vector")
"""The CoM estimator's state carried from one step to the next."""
EST_OUT = ("a_left_model", "R_model")
"""The CoM estimator's per-step results."""


def _compare(fast: Stabilizer, slow: Stabilizer, a, b, k: int) -> None:
    """The references ``a`` and ``b`` of one step and the state both stabilisers hold after
    it agree within RTOL (the discrete state exactly)."""
    for name, x, y in zip(("q_ref", "dq_ref", "ddq_ref"), a, b, strict=True):
        assert_close(x, y, (k, name))
    for attr in STATE:
        assert_close(getattr(fast, attr), getattr(slow, attr), (k, attr))
    assert np.array_equal(fast._loaded, slow._loaded) and fast._newest == slow._newest, k
    for attr in EST_STATE + EST_OUT:
        assert_close(getattr(fast._est, attr), getattr(slow._est, attr), (k, attr))
    for x, y in zip(fast._est.R_feet, slow._est.R_feet, strict=True):
        assert_close(x, y, (k, "R_feet"))


def _sync(fast: Stabilizer, slow: Stabilizer) -> None:
    """Give ``fast`` the state of ``slow`` (copies; the compiled step re-packs it on its
    next call, as after a step_numpy), so that each step is compared from the same state."""
    for attr in ("offset", "hip_offset", "foot_shift", "hip_shift", "swing_corr", "dcom",
                 "_ik_delta", "_loaded"):
        setattr(fast, attr, getattr(slow, attr).copy())
    fast._newest = slow._newest
    fast._c_last = None if slow._c_last is None else slow._c_last.copy()
    for attr in EST_STATE:
        setattr(fast._est, attr, getattr(slow._est, attr).copy())
    fast._est.R_feet = tuple(R.copy() for R in slow._est.R_feet)


@pytest.mark.parametrize("name", list(STEP_CONFIGS))
def test_stabilizer_step_kernel_equals_step_numpy(reference, name):
    """Stabilizer.step (one compiled kernel) and step_numpy, from the same state and fed the
    same random measurements around the walking reference at every sample of the default
    walk (start, 10 steps, stop; loads following the planned stance with random flips, so
    touchdowns, settling, re-anchoring, the swing-foot correction and unloaded-foot levelling
    all happen), give the same references and state within RTOL at every sample, and the
    same discrete state (loaded feet, newest foot)."""
    params, ref = reference
    cfg = STEP_CONFIGS[name]
    fast = Stabilizer(ref, params, cfg, 1e-3)
    slow = Stabilizer(ref, params, cfg, 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(ref.t.size):
        args = (k, *_measurements(ref, k, rng))
        a = fast.step(*args)
        b = slow.step_numpy(*args)
        _compare(fast, slow, a, b, k)
        _sync(fast, slow)
    assert np.any(slow.foot_shift != 0.0) == cfg.reanchor
    if cfg.T_swing > 0.0:
        assert np.any(slow.swing_corr != 0.0)
    if cfg.reanchor:
        assert slow._newest >= 0


def test_stabilizer_step_numpy_then_step_continues_the_same(reference):
    """Mixing the two paths on one stabiliser (numpy steps, then compiled ones, then numpy
    again) continues like a stabiliser that ran numpy steps throughout, within RTOL over
    600 steps without re-synchronising: the compiled path takes over the state the numpy
    path left and hands its own back."""
    params, ref = reference
    mixed = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    slow = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    rng = np.random.default_rng(RNG_SEED)
    for k in range(2000, 2600):
        args = (k, *_measurements(ref, k, rng))
        a = (mixed.step_numpy if k < 2200 or 2400 <= k < 2450 else mixed.step)(*args)
        b = slow.step_numpy(*args)
        _compare(mixed, slow, a, b, k)


LAW_CASES = [("pid", 1, False)] + [(law, m, est) for law in ("tde-ipid", "tde-ipidesmc")
                                   for m in (1, 3) for est in (False, True)]


@pytest.mark.parametrize(("law", "eps_steps", "estimate_ddy"), LAW_CASES)
def test_law_kernel_equals_the_numpy_equations(law, eps_steps, estimate_ddy):
    """Each control law's compiled step equals the numpy form of its equations
    (``tests/controller/reference_laws.py``) within RTOL (torque, integral, F̂, sliding
    variable), with the measured and the differenced acceleration, over random samples
    that saturate the torque and trigger the anti-windup."""
    ov: dict = {}
    if law != "pid":
        ov.update(eps_steps=eps_steps, estimate_ddy=estimate_ddy)
    fast = make_controller(law, dt=1e-3, overrides=ov, params=ExoParams())
    slow = ReferenceLaw(make_config(law, dt=1e-3, overrides=ov, params=ExoParams()))
    rng = np.random.default_rng(RNG_SEED + eps_steps)
    scale = np.array([[0.05], [1.0], [50.0], [0.05], [1.0], [50.0]])
    tau_max = slow.tau_max
    saturated = 0
    for k in range(3000):
        x = rng.standard_normal((6, 10)) * scale * (20.0 if k % 300 < 20 else 1.0)
        u = fast.step(k * 1e-3, *x)
        u0 = slow.step(*x)
        assert_close(u, u0, (k, "tau"))
        saturated += int(np.any(np.abs(u0) == tau_max))
        assert_close(fast.integral, slow.integral, (k, "integral"))
        if law != "pid":
            assert_close(fast.F_hat, slow.F_hat, (k, "F_hat"))
        if law == "tde-ipidesmc":
            assert_close(fast.s, slow.s, (k, "s"))
    assert saturated > 50  # saturation (and so the anti-windup) was exercised


def test_law_errors_name_the_input_and_keep_the_memory():
    """A non-finite input or an input of the wrong shape raises a ControllerError naming
    the input and joint, and leaves the memory as it was (the next good sample gives the
    torque of a law that never saw the bad one); lists (not float64 arrays) work."""
    law = make_controller("tde-ipidesmc", dt=1e-3)
    twin = make_controller("tde-ipidesmc", dt=1e-3)
    z = np.zeros(10)
    bad = z.copy()
    bad[3] = np.nan
    with pytest.raises(ControllerError, match=r"dy\[4\]") as info:
        law.step(0.0, z, bad, z, z, z, z)
    assert info.value.joint == 4
    with pytest.raises(ControllerError, match="shape"):
        law.step(0.0, z, z, z, z, z, np.zeros(9))
    with pytest.raises(ControllerError, match="shape"):
        law.step(0.0, z, z, z, z, z, np.zeros((10, 1)))
    u = law.step(0.0, [0.0] * 10, z, z, [0.01] * 10, z, z)
    assert np.array_equal(u, twin.step(0.0, z, z, z, np.full(10, 0.01), z, z))

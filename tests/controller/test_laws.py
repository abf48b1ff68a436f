"""Run-time behaviour shared by the three laws: input checks, saturation, TDE memory, reset."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from controller import (
    KINDS,
    JointController,
    PIDController,
    TDEiPIDConfig,
    TDEiPIDController,
    make_controller,
)
from controller.errors import ControllerError

N = 3
Z = np.zeros(N)


def _ctrl(kind: str, **ov) -> JointController:
    base = {"alpha": 2.0, "bandwidth": 10.0, "tau_max": [5.0, 6.0, 7.0]}
    return make_controller(kind, dt=1e-3, n_joints=N, overrides={**base, **ov})


@pytest.mark.parametrize("kind", KINDS)
def test_every_law_satisfies_the_protocol(kind):
    """Every law is a JointController and returns a (n,) float array."""
    ctrl = _ctrl(kind)
    assert isinstance(ctrl, JointController)
    u = ctrl.step(0.0, Z, Z, Z, Z + 0.1, Z, Z)
    assert u.shape == (N,) and u.dtype == float


@pytest.mark.parametrize("kind", KINDS)
def test_bad_inputs_raise_controller_error_with_time_and_joint(kind):
    """Non-finite inputs name the joint and time; wrong shapes and stalled time raise too."""
    ctrl = _ctrl(kind)
    bad = np.array([0.0, np.nan, 0.0])
    with pytest.raises(ControllerError) as info:
        ctrl.step(0.5, Z, bad, Z, Z, Z, Z)
    assert info.value.joint == 2 and info.value.time == 0.5 and "dy[2]" in str(info.value)
    with pytest.raises(ControllerError):
        ctrl.step(0.0, np.zeros(4), Z, Z, Z, Z, Z)
    with pytest.raises(ControllerError) as info:
        ctrl.step(0.0, Z, Z, Z, np.array([0, 0, np.inf]), Z, Z)
    assert info.value.joint == 3
    ctrl.step(0.0, Z, Z, Z, Z, Z, Z)
    with pytest.raises(ControllerError):
        ctrl.step(0.0, Z, Z, Z, Z, Z, Z)  # time does not advance
    with pytest.raises(ControllerError):
        ctrl.step(0.0025, Z, Z, Z, Z, Z, Z)  # not one period later
    ctrl.step(0.001, Z, Z, Z, Z, Z, Z)  # one period later is fine
    assert isinstance(info.value, ArithmeticError)


def test_huge_inputs_never_give_a_non_finite_torque():
    """With unlimited torque, an overflowing law raises instead of returning inf/nan."""
    ctrl = make_controller("tde-ipid", dt=1e-3, n_joints=1,
                           overrides={"alpha": 1e-300, "tau_max": np.inf})
    with pytest.raises(ControllerError) as info:
        ctrl.step(0.0, [0.0], [0.0], [0.0], [1e300], [0.0], [0.0])
    assert info.value.joint == 1


@settings(max_examples=60, deadline=None)
@given(kind=st.sampled_from(KINDS),
       data=arrays(float, (20, 6, N), elements=st.floats(-1e3, 1e3)))
def test_applied_torque_never_exceeds_limits(kind, data):
    """For arbitrary finite inputs, |u_j| ≤ tau_max_j and u is finite at every sample."""
    ctrl = _ctrl(kind)
    lim = np.array([5.0, 6.0, 7.0])
    for k, (y, dy, ddy, yr, dyr, ddyr) in enumerate(data):
        u = ctrl.step(k * 1e-3, y, dy, ddy, yr, dyr, ddyr)
        assert np.all(np.isfinite(u)) and np.all(np.abs(u) <= lim)


@pytest.mark.parametrize("kind", ["tde-ipid", "tde-ipidesmc"])
def test_tde_memory_holds_the_applied_saturated_torque(kind):
    """F̂ at the next sample uses the saturated torque: F̂ = ÿ - α·u_applied (Eq. 23)."""
    ctrl = _ctrl(kind)
    u0 = ctrl.step(0.0, Z, Z, Z, Z + 1.0, Z, Z)  # 1 rad error: saturates
    np.testing.assert_allclose(np.abs(u0), [5.0, 6.0, 7.0])
    ddy1 = np.array([0.3, -0.2, 0.1])
    ctrl.step(1e-3, Z, Z, ddy1, Z, Z, Z)
    np.testing.assert_allclose(ctrl.F_hat, ddy1 - 2.0 * u0, rtol=1e-14)


def test_tde_delay_of_several_periods():
    """With ε = m·dt, F̂_k = ÿ_{k-m+1} - α·u_{k-m} (acceleration produced by u_{k-m})."""
    m, a = 3, 2.0
    ctrl = _ctrl("tde-ipid", eps_steps=m)
    rng = np.random.default_rng(1)
    us, accs = [], []
    for k in range(10):
        acc = rng.normal(size=N)
        accs.append(acc)
        ctrl.step(k * 1e-3, rng.normal(size=N) * 0.01, Z, acc, Z, Z, Z)
        if k >= m:
            np.testing.assert_allclose(ctrl.F_hat, accs[k - m + 1] - a * us[k - m], rtol=1e-13)
        us.append(ctrl.u_last.copy())


def test_estimate_ddy_uses_backward_differences_and_ignores_ddy():
    """estimate_ddy: ÿ ≈ (ẏ_k - ẏ_{k-1})/dt; the measured ddy may be NaN."""
    ctrl = _ctrl("tde-ipid", estimate_ddy=True)
    nan = np.full(N, np.nan)
    dy0, dy1 = np.array([0.1, 0.2, 0.3]), np.array([0.2, 0.1, 0.35])
    u0 = ctrl.step(0.0, Z, dy0, nan, Z, Z, Z)
    np.testing.assert_allclose(ctrl.F_hat, 0.0)
    ctrl.step(1e-3, Z, dy1, nan, Z, Z, Z)
    np.testing.assert_allclose(ctrl.F_hat, (dy1 - dy0) / 1e-3 - 2.0 * u0, rtol=1e-12)


@pytest.mark.parametrize("kind", ["tde-ipid", "tde-ipidesmc"])
def test_tde_window_cancels_a_two_sample_flicker_of_the_acceleration(kind):
    """An exact plant ÿ_k = F + α u_{k-1} whose measured acceleration flickers by ±A from
    one sample to the next (an encoder read every other sample): one sample's estimate is
    F ± A, the mean over a 2-sample window (``tde_window`` = 2 dt) is F again, to rounding.
    With the velocity differenced instead (``estimate_ddy``), a velocity that moves only on
    every other sample gives the same: the window's difference is the true mean
    acceleration."""
    F, A, a = np.array([3.0, -2.0, 0.5]), np.array([40.0, 25.0, 60.0]), 2.0
    for window, tol in ((0.0, None), (2e-3, 1e-9)):
        ctrl = _ctrl(kind, tde_window=window)
        u_prev = np.zeros(N)
        for k in range(40):
            ddy = F + a * u_prev + (A if k % 2 else -A)
            u_prev = ctrl.step(k * 1e-3, Z, Z, ddy, Z, Z, Z)
            if k >= 2 and tol is None:
                np.testing.assert_allclose(np.abs(ctrl.F_hat - F), A, rtol=1e-9)
            elif k >= 2:
                np.testing.assert_allclose(ctrl.F_hat, F, rtol=0, atol=tol)
    ctrl = _ctrl(kind, estimate_ddy=True, tde_window=2e-3)
    nan, dy, u_prev = np.full(N, np.nan), np.zeros(N), np.zeros(N)
    true_dy = np.zeros(N)
    for k in range(40):
        true_dy = true_dy + (F + a * u_prev) * 1e-3
        if k % 2 == 0:  # the encoder's velocity moves every other sample only
            dy = true_dy.copy()
        u_prev = ctrl.step(k * 1e-3, Z, dy, nan, Z, Z, Z)
        if k >= 4 and k % 2 == 0:  # windows that end on a fresh reading span both samples
            np.testing.assert_allclose(ctrl.F_hat, F, rtol=0, atol=1e-6)


@pytest.mark.parametrize("kind", KINDS)
def test_reset_reproduces_the_same_torques(kind):
    """After reset() the same inputs give bit-identical torques (deterministic, no leftovers)."""
    ctrl = _ctrl(kind)
    rng = np.random.default_rng(7)
    inputs = rng.normal(size=(30, 6, N)) * 0.1

    def run() -> np.ndarray:
        return np.array([ctrl.step(k * 1e-3, *inp) for k, inp in enumerate(inputs)])

    first = run()
    ctrl.reset()
    np.testing.assert_array_equal(run(), first)


def _blocked_run(ctrl: PIDController | TDEiPIDController, n_block: int, n_free: int):
    """A joint held at 0 (blocked) while the reference is 1 rad, then released to track 0.

    Returns the integrals during the block and the torques after the release.
    """
    integrals, u_free = [], []
    for k in range(n_block):
        ctrl.step(k * 1e-3, [0.0], [0.0], [0.0], [1.0], [0.0], [0.0])
        integrals.append(ctrl.integral[0])
    for k in range(n_block, n_block + n_free):
        u_free.append(ctrl.step(k * 1e-3, [0.0], [0.0], [0.0], [0.0], [0.0], [0.0])[0])
    return np.array(integrals), np.array(u_free)


def test_pid_integral_does_not_wind_up():
    """While saturated for 2 s, ∫e stops growing; after release the torque leaves the limit at once."""
    pid = make_controller("pid", dt=1e-3, n_joints=1,
                          overrides={"Kp": 50.0, "Ki": 100.0, "Kd": 1.0, "tau_max": 60.0})
    integrals, u_free = _blocked_run(pid, 2000, 5)  # type: ignore[arg-type]
    # unsaturated while Kp e + Ki ∫e ≤ 60, i.e. ∫e ≤ 0.1 rad·s, then frozen
    assert integrals[-1] <= 0.1 + 1e-3 + 1e-12
    assert integrals[-1] == integrals[-1000]  # frozen for the last second
    assert abs(u_free[0]) < 60.0  # with e = 0 the torque is Ki ∫e ≈ 10 N·m, not saturated


def test_ipid_integral_does_not_wind_up():
    """The TDE-iPID integral freezes while the applied torque is saturated."""
    ctrl = TDEiPIDController(TDEiPIDConfig(dt=1e-3, Kp=(100.0,), Ki=(100.0,), Kd=(0.0,),
                                           tau_max=(5.0,), alpha=(1.0,)))
    integrals, _ = _blocked_run(ctrl, 2000, 1)
    assert integrals[-1] < 0.05  # naive integration would give 2 rad·s
    assert integrals[-1] == integrals[-1000]

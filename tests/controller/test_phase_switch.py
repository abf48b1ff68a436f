"""Run-time α / gain switches of the laws keep the torque continuous (phase-dependent M̄)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from controller import make_controller
from controller.errors import ConfigError, ControllerError
from controller.phase_alpha import PhaseAlpha
from controller.phase_law import PhaseScheduledLaw

DT = 1e-3
N = 3


def _law(kind):
    ov = {"alpha": [10.0] * N, "Kp": [400.0] * N, "Ki": [1000.0] * N, "Kd": [40.0] * N,
          "tau_max": [1e6] * N}
    if kind == "tde-ipidesmc":
        ov.update(c=[10.0] * N, E=[5.0] * N, eta=[1.0] * N, delta=[0.5] * N)
    return make_controller(kind, dt=DT, n_joints=N, overrides=ov)


def _drive(law, n, seed=0):
    """n samples of random but smooth inputs; returns the last inputs used."""
    rng = np.random.default_rng(seed)
    args = None
    for k in range(n):
        t = k * DT
        args = (np.sin(t + np.arange(N)) * 0.1, rng.normal(0, 0.2, N), rng.normal(0, 5, N),
                np.full(N, 0.05), np.zeros(N), np.zeros(N))
        law.step(t, *args)
    return args


@pytest.mark.parametrize("kind", ["tde-ipid", "tde-ipidesmc"])
def test_alpha_switch_scales_only_the_increment(kind):
    """After set_alpha(α/r) the torque is u_{k-1} + r·(increment without the switch): the
    delay line of applied torques stays consistent, the switch adds no jump of its own."""
    law = _law(kind)
    _drive(law, 50)
    twin = copy.deepcopy(law)
    u_prev = law.u_last.copy()
    r = np.array([4.0, 0.5, 20.0])
    law.set_alpha(law.alpha / r)
    args = (np.full(N, 0.02), np.full(N, 0.1), np.full(N, -1.0), np.full(N, 0.05),
            np.zeros(N), np.zeros(N))
    u_sw = law.step(50 * DT, *args)
    u_no = twin.step(50 * DT, *args)
    assert np.allclose(u_sw - u_prev, r * (u_no - u_prev), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("kind", ["tde-ipid", "tde-ipidesmc"])
def test_alpha_switch_at_equilibrium_leaves_the_torque(kind):
    """With e = ė = 0, ∫e frozen at 0 and ÿ = ÿ_d, a 100× change of α does not move u."""
    law = _law(kind)
    for k in range(20):
        law.step(k * DT, np.zeros(N), np.zeros(N), np.full(N, -3.0), np.zeros(N),
                 np.zeros(N), np.zeros(N))
    u0 = law.u_last.copy()
    assert np.all(np.abs(u0) > 0.1)  # the law holds a non-zero torque
    law.set_alpha(law.alpha * 100.0)
    u1 = law.step(20 * DT, np.zeros(N), np.zeros(N), np.zeros(N), np.zeros(N),
                  np.zeros(N), np.zeros(N))
    assert np.allclose(u1, u0, rtol=1e-12, atol=1e-12)


def test_pid_gain_scale_is_bumpless_in_the_integral():
    """Scaling PID's gains keeps K_I∫e (u unchanged at e = ė = 0) and scales Kp, Kd."""
    law = _law("pid")
    for k in range(30):
        law.step(k * DT, np.zeros(N), np.zeros(N), np.zeros(N), np.full(N, 0.1),
                 np.zeros(N), np.zeros(N))
    Kp0, _, Kd0 = law.gains
    zero = np.zeros(N)
    u0 = law.step(30 * DT, zero, zero, zero, zero, zero, zero)
    law.set_gain_scale([3.0, 0.2, 7.0])
    u1 = law.step(31 * DT, zero, zero, zero, zero, zero, zero)
    assert np.allclose(u1, u0, rtol=1e-12)
    Kp1, _, Kd1 = law.gains
    assert np.allclose(Kp1, Kp0 * [3.0, 0.2, 7.0]) and np.allclose(Kd1, Kd0 * [3.0, 0.2, 7.0])


def test_bad_switch_values_raise():
    """Non-positive α or scale raise ControllerError naming the joint."""
    law = _law("tde-ipid")
    with pytest.raises(ControllerError, match=r"alpha\[2\]"):
        law.set_alpha([1.0, 0.0, 1.0])
    pid = _law("pid")
    with pytest.raises(ControllerError, match=r"scale\[3\]"):
        pid.set_gain_scale([1.0, 1.0, -1.0])


def test_scheduled_law_applies_the_sample_mbar():
    """PhaseScheduledLaw sets α = 1/M̄(k) of sample k = round(t/dt) before each step and
    restores the configured M̄ on reset."""
    law = _law("tde-ipid")
    mb = np.full(N, 0.1)
    w = np.zeros((10, 2))
    w[5:] = [1.0, 0.0]
    sched = PhaseAlpha(mbar_swing=np.full(10, 0.1),
                       mbar_stance=np.full(10, 0.7), weights=w)
    # a 3-joint law: use the first three joints' schedule
    wrapped = PhaseScheduledLaw(law, _Sub(sched, N), mb)
    wrapped.reset()
    for k in range(8):
        wrapped.step(k * DT, *[np.zeros(N)] * 6)
        expect = 0.7 if k >= 5 else 0.1
        assert np.allclose(1.0 / law.alpha, expect)
    wrapped.reset()
    assert np.allclose(law.alpha, 10.0)
    with pytest.raises(ConfigError):
        PhaseScheduledLaw(law, sched, np.ones(N + 1))


class _Sub:
    """The first n joints of a 10-joint schedule."""

    def __init__(self, sched, n):
        self.sched, self.n = sched, n

    def mbar(self, k):
        return self.sched.mbar(k)[: self.n]

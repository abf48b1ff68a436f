"""TDE-iPIDESMC: the composed form equals Eq. (38); reaching; robustness beyond TDE."""

from __future__ import annotations

import numpy as np
import pytest

from controller import (
    TDEiPIDConfig,
    TDEiPIDController,
    TDEiPIDESMCConfig,
    TDEiPIDESMCController,
    sat,
)
from tests.controller.sampled import simulate

ALPHA0 = 2.0  # [rad/(s²·N·m)]
LAM = 20.0  # [rad/s]
DT = 1e-3  # [s]


def _ref(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (np.array([0.3 * np.sin(2 * t)]), np.array([0.6 * np.cos(2 * t)]),
            np.array([-1.2 * np.sin(2 * t)]))


def _fast_F_plant(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """ÿ = 20 sin(2π·5 t) + α₀u: with ε = 10 ms, |F - F̂| ≈ 20·31.4·0.01 ≈ 6.3 rad/s² < E."""
    return np.array([x[1], 20.0 * np.sin(2 * np.pi * 5.0 * t) + ALPHA0 * u[0]])


def _esmc(delta: float, eps_steps: int = 10, E: float = 10.0, eta: float = 5.0,
          alpha: float = ALPHA0, Ki: float = LAM**3) -> TDEiPIDESMCController:
    return TDEiPIDESMCController(TDEiPIDESMCConfig(
        dt=DT, Kp=(3 * LAM**2,), Ki=(Ki,), Kd=(3 * LAM,), tau_max=(np.inf,), alpha=(alpha,),
        eps_steps=eps_steps, c=(LAM,), E=(E,), eta=(eta,), delta=(delta,)))


def test_sat_is_eq39():
    """sat(s) is 1 above Δ, s/Δ inside the boundary layer and -1 below -Δ (Eq. 39)."""
    s = np.array([-3.0, -0.5, -0.1, 0.0, 0.25, 0.5, 7.0])
    np.testing.assert_allclose(sat(s, 0.5), [-1, -1, -0.2, 0, 0.5, 1, 1], rtol=0, atol=1e-15)


def test_composed_form_equals_collapsed_eq38():
    """Eq. (26)+(31)+(34) as implemented equals Eq. (38) recomputed from the recorded run."""
    alpha, c, K, delta = 1.5, LAM, 15.0, 0.2  # α ≠ α₀: F̂ is imperfect, s crosses the layer
    ctrl = _esmc(delta, eps_steps=1, alpha=alpha)
    tr = simulate(ctrl, _fast_F_plant, np.array([0.2, -1.0]), _ref, dt=DT, n_steps=600)
    u_prev = np.concatenate([[0.0], tr.u[:-1, 0]])
    F_hat = tr.ddy[:, 0] - alpha * u_prev  # Eq. (23), ε = one period
    de = tr.dy_ref[:, 0] - tr.dy[:, 0]
    s = c * tr.e[:, 0] + de
    ddy_d = np.array([_ref(t)[2][0] for t in tr.t])
    u38 = -(F_hat - ddy_d) / alpha + c * de / alpha + K * sat(s, delta) / alpha
    assert np.max(np.abs(s)) > 5 * delta and np.min(np.abs(s)) < delta  # both regimes used
    np.testing.assert_allclose(tr.u[:, 0], u38, rtol=1e-9, atol=1e-9 * np.max(np.abs(u38)))


def test_sliding_variable_reaches_layer_in_bounded_time_and_stays():
    """|s| reaches Δ within (|s₀|-Δ)/η and stays in the layer under |e_est| ≤ E (Eq. 32-36)."""
    delta, eta = 0.15, 5.0
    ctrl = _esmc(delta, eta=eta)
    tr = simulate(ctrl, _fast_F_plant, np.array([-0.2, 0.0]), _ref, dt=DT, n_steps=1500,
                  probe=lambda c_: c_.s.copy())
    s = tr.extra[:, 0]
    s0 = abs(s[0])
    assert s0 > 20 * delta
    inside = np.abs(s) <= delta
    k_reach = int(np.argmax(inside))
    assert inside[k_reach]
    assert tr.t[k_reach] <= (s0 - delta) / eta
    assert np.all(np.abs(s[k_reach:]) <= delta)


def test_esmc_beats_tde_ipid_when_tde_cannot_cancel_the_disturbance():
    """With a 5 Hz F and ε = 10 ms (|F-F̂| up to ~6 rad/s²), ESMC's RMS error < TDE-iPID's / 2."""
    ipid = TDEiPIDController(TDEiPIDConfig(
        dt=DT, Kp=(3 * LAM**2,), Ki=(LAM**3,), Kd=(3 * LAM,), tau_max=(np.inf,),
        alpha=(ALPHA0,), eps_steps=10))
    # same surface pole c = λ; boundary layer sized for a 5λ linear gain: Δ = K / (5λ)
    esmc = _esmc(delta=15.0 / (5 * LAM))
    rms = {}
    for name, ctrl in (("ipid", ipid), ("esmc", esmc)):
        tr = simulate(ctrl, _fast_F_plant, np.array([0.0, 0.0]), _ref, dt=DT, n_steps=1500)
        rms[name] = float(np.sqrt(np.mean(tr.e[500:, 0] ** 2)))
    assert rms["esmc"] < 0.5 * rms["ipid"]


@pytest.mark.parametrize("delta", [0.05, 1.0])
def test_esmc_keeps_tracking_error_bounded_by_layer(delta):
    """After reaching, |e| ≤ Δ/c plus the decay of the initial error (s = c e + ė, Eq. 29)."""
    ctrl = _esmc(delta)
    tr = simulate(ctrl, _fast_F_plant, np.array([0.0, 0.0]), _ref, dt=DT, n_steps=800)
    assert np.max(np.abs(tr.e[300:, 0])) <= delta / LAM * 1.05

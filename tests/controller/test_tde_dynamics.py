"""TDE-iPID on plants that really are ultra-local models, and TDE's stability boundary."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from controller import PIDConfig, PIDController, TDEiPIDConfig, TDEiPIDController
from tests.controller.sampled import simulate

ALPHA0 = 2.0  # true input gain of the ultra-local plant [rad/(s²·N·m)]
LAM = 20.0  # design bandwidth [rad/s]
KP, KI, KD = 3 * LAM**2, LAM**3, 3 * LAM  # triple pole at -LAM


def _F(t: float) -> float:
    """Unknown smooth part of the plant [rad/s²]."""
    return 30.0 * np.sin(7.0 * t) + 10.0 * np.cos(3.0 * t) - 15.0


def _ulm(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    return np.array([x[1], _F(t) + ALPHA0 * u[0]])


def _ref(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (np.array([0.3 * np.sin(2 * t)]), np.array([0.6 * np.cos(2 * t)]),
            np.array([-1.2 * np.sin(2 * t)]))


def _designed_error(t: np.ndarray, e0: float, de0: float) -> np.ndarray:
    """e(t) of ë + K_D ė + K_p e + K_I ∫e = 0 with ∫e(0) = 0 (independent linear ODE)."""
    A = np.array([[0, 1, 0], [0, 0, 1], [-KI, -KP, -KD]], dtype=float)  # z = ∫e
    sol = solve_ivp(lambda _t, z: A @ z, (0, t[-1]), [0.0, e0, de0], t_eval=t,
                    rtol=1e-11, atol=1e-13, method="DOP853")
    return sol.y[1]


def _run(kind: str, dt: float, t_end: float = 0.5):
    x0 = np.array([0.1, 0.0])  # e0 = -0.1 rad, ė0 = +0.6 rad/s
    if kind == "pid":
        m_bar = 1.0 / ALPHA0
        ctrl = PIDController(PIDConfig(dt=dt, Kp=(m_bar * KP,), Ki=(m_bar * KI,),
                                       Kd=(m_bar * KD,), tau_max=(np.inf,)))
    else:
        ctrl = TDEiPIDController(TDEiPIDConfig(dt=dt, Kp=(KP,), Ki=(KI,), Kd=(KD,),
                                               tau_max=(np.inf,), alpha=(ALPHA0,)))
    tr = simulate(ctrl, _ulm, x0, _ref, dt=dt, n_steps=round(t_end / dt) + 1)
    e_design = _designed_error(tr.t, -0.1, 0.6)
    return np.max(np.abs(tr.e[:, 0] - e_design))


def test_tde_ipid_follows_designed_error_dynamics_to_first_order_in_dt():
    """With α = α₀, TDE-iPID's error follows ë+K_Dė+K_pe+K_I∫e=0; the deviation is O(dt)."""
    dev_1ms = _run("tde-ipid", 1e-3)
    dev_05ms = _run("tde-ipid", 5e-4)
    assert dev_1ms < 0.03 * 0.1  # within 3 % of the initial error 0.1 rad
    assert 1.6 < dev_1ms / dev_05ms < 2.4  # first-order convergence to the designed dynamics


def test_pid_with_the_same_polynomial_does_not_cancel_F():
    """The same error polynomial as a PID on the nominal inertia leaves F uncancelled."""
    assert _run("pid", 1e-3) > 10.0 * _run("tde-ipid", 1e-3)


J_PEND = 0.8 * 0.5**2  # point mass 0.8 kg on a 0.5 m rod [kg·m²]


def _pendulum(t: float, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    return np.array([x[1], (u[0] - 0.8 * 9.81 * 0.5 * np.sin(x[0])) / J_PEND])


def _pendulum_peak_torque(m_bar: float, n_steps: int = 400) -> tuple[float, float]:
    ctrl = TDEiPIDController(TDEiPIDConfig(dt=1e-3, Kp=(400.0,), Ki=(0.0,), Kd=(40.0,),
                                           tau_max=(np.inf,), alpha=(1.0 / m_bar,)))
    ref = lambda t: (np.array([0.2 * np.sin(3 * t)]), np.array([0.6 * np.cos(3 * t)]),
                     np.array([-1.8 * np.sin(3 * t)]))
    tr = simulate(ctrl, _pendulum, np.array([0.0, 0.0]), ref, dt=1e-3, n_steps=n_steps,
                  rtol=1e-9, atol=1e-11)
    return float(np.max(np.abs(tr.u[-50:]))), float(np.max(np.abs(tr.e[-50:])))


def test_tde_stability_boundary_on_pendulum_is_twice_the_inertia():
    """TDE on a pendulum of inertia J is stable for nominal inertia 1/α = 1.9 J, unstable at 2.1 J."""
    u_stable, e_stable = _pendulum_peak_torque(1.9 * J_PEND)
    u_unstable, _ = _pendulum_peak_torque(2.1 * J_PEND)
    assert e_stable < 1e-3  # tracks the 0.2 rad sine to 1 mrad
    assert u_stable < 1.0  # the torque needed is ~0.4 N·m
    assert u_unstable > 1e6  # alternating-sign growth ~ (1 - 2.1)^k

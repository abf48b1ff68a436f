"""The pelvis-attitude complementary filter (controller.stabilizer.attitude)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from controller.stabilizer.attitude import AttitudeFilter, rpy_rates
from controller.stabilizer.estimator import rpy_matrix

DT = 1e-3  # [s]


def _rpy(t: float) -> np.ndarray:
    """A walking-like attitude history [rad]: roll and pitch sway, a slow yaw turn."""
    return np.array([0.05 * np.sin(2 * np.pi * 1.3 * t), 0.03 * np.sin(2 * np.pi * 0.7 * t + 1.0),
                     0.1 * t])


def _omega(t: float, h: float = 1e-6) -> np.ndarray:
    """World-frame angular velocity of ``_rpy`` [rad/s], from the rotation matrices alone
    (scipy's rotation vector of R(t + h) R(t - h)ᵀ over 2h; not from Euler-rate formulas)."""
    R1, R0 = rpy_matrix(*_rpy(t + h)), rpy_matrix(*_rpy(t - h))
    return Rotation.from_matrix(R1 @ R0.T).as_rotvec() / (2 * h)


def test_rpy_rates_invert_the_world_rate_of_an_attitude_history():
    """rpy_rates(rpy, ω) equals the time derivative of roll, pitch, yaw (central
    differences of the history) when ω is the world rate of the same rotation."""
    for t in (0.1, 0.77, 1.9):
        want = (_rpy(t + 1e-6) - _rpy(t - 1e-6)) / 2e-6
        np.testing.assert_allclose(rpy_rates(_rpy(t), _omega(t)), want, atol=1e-6)


def test_exact_readings_are_followed_without_lag():
    """With exact attitude and rate readings the estimate stays on the true attitude:
    within 1e-5 rad over 3 s of sway and turning (measured 4.3e-6 rad, the trapezoidal
    integration error that the pull towards the reading keeps bounded), where a first-order
    low-pass of the same time constant lags the 1.3 Hz roll by up to 0.05 rad."""
    f = AttitudeFilter(0.5, DT)
    errs = []
    for k in range(3000):
        t = k * DT
        est = f.step(_rpy(t), _omega(t))
        errs.append(np.abs((est - _rpy(t) + np.pi) % (2 * np.pi) - np.pi).max())
    assert max(errs) < 1e-5
    assert errs[0] == 0.0  # the first sample is the reading itself


def test_white_attitude_noise_is_reduced_as_the_first_order_theory_says():
    """White attitude noise σ leaves σ·sqrt(g / (2 - g)), g = dt/T, in the estimate
    (the stationary variance of x_k = (1 - g) x_{k-1} + g n_k); checked over 40 000
    samples within 10 % (the estimate of a standard deviation from ~40 000 / (2/g)
    independent stretches)."""
    sigma, T = 8.7e-3, 0.5
    f = AttitudeFilter(T, DT)
    rng = np.random.default_rng(7)
    errs = []
    for k in range(40000):
        t = k * DT
        est = f.step(_rpy(t) + rng.normal(0.0, sigma, 3), _omega(t))
        if k >= 5000:
            errs.append((est - _rpy(t) + np.pi) % (2 * np.pi) - np.pi)  # yaw modulo 2π
    g = DT / T
    want = sigma * np.sqrt(g / (2 - g))
    got = np.sqrt(np.mean(np.square(errs), axis=0))
    np.testing.assert_allclose(got, want, rtol=0.10)


def test_a_yaw_reading_that_wraps_at_pi_is_followed_across_the_wrap():
    """Turning at 1 rad/s through yaw = π, with the reading wrapped to (-π, π] as an IMU
    reports it, the estimate (wrapped alike) stays within 1e-4 rad of the true yaw modulo
    2π: the wrap is not taken as a 2π attitude error."""
    f = AttitudeFilter(0.5, DT)
    worst = 0.0
    for k in range(2000):
        t = k * DT
        true = np.array([0.0, 0.0, 2.5 + 1.0 * t])  # passes π at t ≈ 0.64 s
        reading = (true + np.pi) % (2 * np.pi) - np.pi
        est = f.step(reading, np.array([0.0, 0.0, 1.0]))
        d = (est[2] - true[2] + np.pi) % (2 * np.pi) - np.pi
        worst = max(worst, abs(d))
        assert -np.pi < est[2] <= np.pi
    assert worst < 1e-4


def test_reset_starts_again_from_the_reading():
    """After a reset the next estimate is that sample's reading, whatever came before."""
    f = AttitudeFilter(0.5, DT)
    for k in range(10):
        f.step(np.full(3, 0.1), np.ones(3))
    f.reset()
    np.testing.assert_array_equal(f.step(np.array([0.01, -0.02, 0.3]), np.ones(3)),
                                  [0.01, -0.02, 0.3])


@pytest.mark.parametrize("T, dt", [(0.0, 1e-3), (0.5, 0.0), (-1.0, 1e-3)])
def test_non_positive_constants_are_refused(T, dt):
    """T and dt must be positive."""
    with pytest.raises(ValueError, match="must be > 0"):
        AttitudeFilter(T, dt)

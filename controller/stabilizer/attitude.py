"""Pelvis attitude from a noisy attitude reading and the IMU rate (complementary filter).

An IMU's attitude output (``pelvis_rpy``) carries noise that a stabiliser must not feed
through: the CoM estimate turns 1 mrad of roll into about 1 mm of CoM, and the ZMP target's
velocity term differentiates it. Its rate gyro (``pelvis_omega``) is far quieter. The
filter integrates the rate and pulls the integral towards the attitude reading with time
constant ``T`` [s]:

.. math:: \\hat\\theta_k = \\hat\\theta_{k-1} + dt\\,\\dot\\theta(\\hat\\theta_{k-1}, \\omega_k)
          + \\frac{dt}{T}\\,(\\theta_k - \\hat\\theta_{k-1})

with the roll-pitch-yaw rates of the world-frame rate ``ω`` (``R = Rz(yaw) Ry(pitch)
Rx(roll)``, the plant's convention): ``roll' = (cos ψ ω_x + sin ψ ω_y) / cos θ``,
``pitch' = -sin ψ ω_x + cos ψ ω_y``, ``yaw' = ω_z + sin θ roll'``. White attitude noise of
σ leaves σ·sqrt(g / (2 - g)), g = dt / T, in the estimate (0.032 σ at dt = 1 ms,
T = 0.5 s), without the lag a low-pass filter of that reach would add: the rate carries
the motion.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

__all__ = ["AttitudeFilter", "rpy_rates"]


def rpy_rates(rpy: Sequence[float], omega: Sequence[float]) -> tuple[float, float, float]:
    """Roll, pitch and yaw rates [rad/s] at attitude ``rpy`` (3,) [rad] for the world-frame
    angular velocity ``omega`` (3,) [rad/s] (module docstring)."""
    pitch, yaw = float(rpy[1]), float(rpy[2])
    w0, w1 = float(omega[0]), float(omega[1])
    cy, sy = math.cos(yaw), math.sin(yaw)
    d_roll = (cy * w0 + sy * w1) / math.cos(pitch)
    return (d_roll, -sy * w0 + cy * w1, float(omega[2]) + math.sin(pitch) * d_roll)


class AttitudeFilter:
    """The complementary filter of the module docstring.

    Parameters
    ----------
    T : float
        Time constant of the pull towards the attitude reading [s] (> 0).
    dt : float
        Sample period [s].
    """

    def __init__(self, T: float, dt: float) -> None:
        if not T > 0.0 or not dt > 0.0:
            raise ValueError(f"T and dt must be > 0 (T = {T}, dt = {dt})")
        self.T = float(T)
        self.dt = float(dt)
        self._est = [0.0, 0.0, 0.0]
        self._w = [0.0, 0.0, 0.0]
        self._started = False

    def reset(self) -> None:
        """Forget the estimate: the next sample starts from its attitude reading."""
        self._est = [0.0, 0.0, 0.0]
        self._w = [0.0, 0.0, 0.0]
        self._started = False

    def step(self, rpy: NDArray[np.float64], omega: NDArray[np.float64]
             ) -> NDArray[np.float64]:
        """The estimate after one sample of attitude ``rpy`` (3,) [rad] and world-frame rate
        ``omega`` (3,) [rad/s] (a copy). Runs on Python floats: once per control sample."""
        w = omega.tolist()
        if not self._started:
            self._est = rpy.tolist()
            self._w = w
            self._started = True
            return np.array(self._est)
        est = self._est
        r0, r1 = rpy_rates(est, self._w), rpy_rates(est, w)
        self._w = w
        dt, g = self.dt, self.dt / self.T
        reading = rpy.tolist()
        for i in range(3):
            pred = est[i] + 0.5 * dt * (r0[i] + r1[i])  # the rate's prediction
            est[i] = _wrap(pred + g * _wrap(reading[i] - pred))
        return np.array(est)

    @property
    def estimate(self) -> NDArray[np.float64]:
        """The last estimate (3,) [rad] (zeros before the first sample; a copy)."""
        return np.array(self._est)


def _wrap(a: float) -> float:
    """``a`` [rad] wrapped to (-π, π]."""
    return a - 2.0 * math.pi * math.ceil((a - math.pi) / (2.0 * math.pi))

"""The joints' drives and sensors at run time: command delay, torque lag, torque–speed line,
encoders, IMU and foot load cells (figures: :class:`plant_fmu.actuators.ActuatorParams`).

:class:`Drive` turns the held torque command into the joint torque once per DART step:

.. math::

    u_d[k] = u[k - n_d], \\qquad
    \\tau[k] = \\operatorname{clip}\\big(\\tau[k-1] + (1 - e^{-\\Delta t/T})(u_d[k] - \\tau[k-1]),
    \\; \\tau_{lo}(\\dot q), \\tau_{hi}(\\dot q)\\big)

with ``n_d = actuation_delay / dt`` whole DART steps, the exact zero-order-hold step of the
first-order lag ``T = torque_time_constant`` and the DC-motor line
``tau_hi = min(tau_max, tau_max (1 - dq/w0))``, ``tau_lo = max(-tau_max, tau_max (-1 - dq/w0))``
(``w0 = no_load_speed``, Isaac Lab's ``DCMotorCfg``); the lag's state is the limited torque
(the current cannot exceed what the voltage drives).

:class:`Sensors` measures once per DART step what a real joint reports: the angle quantised
to ``2π/2**bits`` and the velocity and acceleration as its backward differences over the
step. At each output it adds white noise to the pelvis attitude and rate and to the four
load cells of each sole. Both keep their whole state in :meth:`state` (JSON-safe), so a
saved and restored plant continues bit for bit, noise included.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from plant_fmu.actuators import ActuatorParams
from plant_fmu.errors import ParameterError
from plant_fmu.params import N_JOINTS

__all__ = ["Drive", "Sensors", "cell_loads"]

_TWO_PI = 2.0 * math.pi


class Drive:
    """Command delay, torque lag and torque–speed line of the 10 joints.

    Parameters
    ----------
    act : ActuatorParams
        The figures.
    tau_max : (10,) sequence [N·m]
        Joint torque limits.
    dt : float
        DART's time step [s].

    Raises
    ------
    ParameterError
        ``actuation_delay`` not a whole number of DART steps.
    """

    def __init__(self, act: ActuatorParams, tau_max: tuple[float, ...], dt: float) -> None:
        n = act.actuation_delay / dt
        n_delay = round(n)
        if abs(n - n_delay) > 1e-6:
            raise ParameterError("actuation_delay", act.actuation_delay,
                                 f"must be a whole number of DART steps (dart_step = {dt} s)")
        self.n_delay = int(n_delay)
        self._T = act.torque_time_constant
        self._dt = dt
        self._alpha_dt = self._alpha(dt)
        self._tmax = np.array(tau_max, dtype=float)
        w0 = np.array(act.no_load_speed, dtype=float)
        self._limited = w0 > 0.0
        self._inv_w0 = np.where(self._limited, 1.0 / np.where(self._limited, w0, 1.0), 0.0)
        self._line = bool(self._limited.any())
        self._buf = np.zeros((max(self.n_delay, 1), N_JOINTS))
        self._head = 0
        self._elapsed = 0.0  # [s] since the delay line last moved
        self.tau = np.zeros(N_JOINTS)  # joint torque now [N·m]

    def _alpha(self, dt: float) -> float:
        return 1.0 if self._T == 0.0 else -math.expm1(-dt / self._T)

    def reset(self) -> None:
        """No command in flight, zero torque."""
        self._buf[:] = 0.0
        self._head = 0
        self._elapsed = 0.0
        self.tau[:] = 0.0

    def step(self, u: NDArray[np.float64], dq: NDArray[np.float64], dt: float) -> NDArray[
            np.float64]:
        """Advance one DART step of length ``dt`` [s] with command ``u`` [N·m] held and joint
        velocities ``dq`` [rad/s] (joint order); returns the joint torque [N·m] (not copied).

        The delay line moves once per full DART period (the plant's ``dart_step``): a step
        split into shorter ones (event location) delivers the same delayed command over its
        parts and moves the line when they add up to the period."""
        if self.n_delay:
            ud = self._buf[self._head].copy()
            self._elapsed += dt
            if self._elapsed >= self._dt * (1.0 - 1e-9):
                self._elapsed = 0.0
                self._buf[self._head] = u
                self._head = (self._head + 1) % self.n_delay
        else:
            ud = u
        a = self._alpha_dt if dt == self._dt else self._alpha(dt)
        tau = self.tau
        tau += a * (ud - tau)
        if self._line:
            tm = self._tmax
            r = dq * self._inv_w0
            np.clip(tau, np.maximum(-tm, tm * (-1.0 - r)), np.minimum(tm, tm * (1.0 - r)),
                    out=tau)
        return tau

    def state(self) -> dict[str, Any]:
        """JSON-safe state: the delay line (oldest first) and the torque."""
        order = [(self._head + i) % len(self._buf) for i in range(len(self._buf))]
        return {"delay_line": self._buf[order].tolist(), "tau": self.tau.tolist(),
                "elapsed": self._elapsed}

    def restore(self, d: dict[str, Any]) -> None:
        """Continue from :meth:`state`'s dict; raises ``ValueError`` if it does not fit."""
        buf = np.array(d["delay_line"], dtype=float)
        if buf.shape != self._buf.shape:
            raise ValueError(f"delay line of shape {buf.shape}, this plant's is "
                             f"{self._buf.shape} (actuation_delay differs)")
        self._buf[:] = buf
        self._head = 0
        self._elapsed = float(d.get("elapsed", 0.0))
        self.tau[:] = np.array(d["tau"], dtype=float)


def cell_loads(F: float, cop: NDArray[np.float64], corners: NDArray[np.float64]) -> NDArray[
        np.float64]:
    """Loads of four cells at the sole corners [N] that carry ``F`` [N] with centre of
    pressure ``cop`` (x, y) [m] (bilinear shares; ``corners`` (4, 2) [m] in the order
    heel-right, heel-left, toe-right, toe-left of a sole rectangle)."""
    x0, y0 = corners[0]
    x1, y1 = corners[3]
    sx = min(max((cop[0] - x0) / (x1 - x0), 0.0), 1.0) if x1 != x0 else 0.5
    sy = min(max((cop[1] - y0) / (y1 - y0), 0.0), 1.0) if y1 != y0 else 0.5
    return F * np.array([(1 - sx) * (1 - sy), (1 - sx) * sy, sx * (1 - sy), sx * sy])


class Sensors:
    """Encoders (per DART step), IMU and foot load cells (per output) of the plant.

    Parameters
    ----------
    act : ActuatorParams
        The figures.
    q0 : (10,) ndarray [rad]
        Joint angles at reset.
    """

    def __init__(self, act: ActuatorParams, q0: NDArray[np.float64]) -> None:
        bits = np.array(act.encoder_bits)
        self._coded = bits > 0
        self.encoders = bool(self._coded.any())
        self._lsb = np.where(self._coded, _TWO_PI / 2.0 ** bits, 1.0)  # [rad]
        self._imu = np.array([act.imu_noise, act.imu_rate_noise])
        self._force = act.force_sensor_noise / 2.0  # per cell [N]
        self.noisy = bool(self._imu.any() or self._force > 0.0)
        self._seed = act.noise_seed
        self._rng = np.random.Generator(np.random.PCG64(self._seed))
        self.q = np.zeros(N_JOINTS)
        self.dq = np.zeros(N_JOINTS)
        self.ddq = np.zeros(N_JOINTS)
        self._elapsed = 0.0  # [s] since the encoders were last read
        self.reset(q0)

    def quantise(self, q: NDArray[np.float64]) -> NDArray[np.float64]:
        """The encoder reading of angles ``q`` [rad] (exact where ``encoder_bits`` is 0)."""
        return np.where(self._coded, np.round(q / self._lsb) * self._lsb, q)

    def reset(self, q0: NDArray[np.float64]) -> None:
        """At rest in ``q0`` [rad]; the noise generator restarts from its seed."""
        self.q[:] = self.quantise(q0)
        self.dq[:] = 0.0
        self.ddq[:] = 0.0
        self._elapsed = 0.0
        self._rng = np.random.Generator(np.random.PCG64(self._seed))

    def sample(self, q: NDArray[np.float64], dq: NDArray[np.float64],
               ddq: NDArray[np.float64], dt: float, period: float) -> None:
        """One DART step of length ``dt`` [s] with true ``q``, ``dq``, ``ddq`` (joint order):
        quantise, and difference where a joint has an encoder.

        The encoders are read once per ``period`` [s] (the plant's DART step): a step split
        into shorter ones (event location) holds the last reading until its parts add up to
        the period, and the differences are then taken over the time since that reading
        (not over a part, which could be microseconds long)."""
        self._elapsed += dt
        if self._elapsed < period * (1.0 - 1e-9):
            return
        h = self._elapsed
        self._elapsed = 0.0
        qm = self.quantise(q)
        dqm = (qm - self.q) / h
        ddqm = (dqm - self.dq) / h
        c = self._coded
        self.ddq[:] = np.where(c, ddqm, ddq)
        self.dq[:] = np.where(c, dqm, dq)
        self.q[:] = np.where(c, qm, q)

    def noise(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """One output's noise: attitude (3) [rad], rate (3) [rad/s], the 8 load cells [N]."""
        z = self._rng.standard_normal(14)
        return z[0:3] * self._imu[0], z[3:6] * self._imu[1], z[6:14] * self._force

    def foot(self, F: float, cop: list[float], ankle: list[float], yaw: float,
             centre: list[float], half: tuple[float, float],
             cells: NDArray[np.float64]) -> tuple[float, list[float]]:
        """Measured load [N] and CoP (x, y) [m] of one foot from its four load cells.

        ``F`` and ``cop`` are the true load and CoP, ``ankle`` the ankle's x, y (reported
        as the CoP of an unloaded foot, like the true output), ``yaw`` the foot's yaw
        [rad], ``centre`` the sole centre's x, y and ``half`` its half length and width
        [m]; ``cells`` the four cells' noise [N]. The CoP of cells whose noisy sum is at
        most 1 N is the ankle's; otherwise it is their weighted mean, inside the sole.
        """
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = cop[0] - centre[0], cop[1] - centre[1]
        local = np.array([c * dx + s * dy, -s * dx + c * dy])
        hx, hy = half
        corners = np.array([(-hx, -hy), (-hx, hy), (hx, -hy), (hx, hy)])
        f = cell_loads(F, local, corners) + cells
        total = float(f.sum())
        if total <= 1.0:
            return total, [ankle[0], ankle[1]]
        lx = min(max(float(f @ corners[:, 0]) / total, -hx), hx)
        ly = min(max(float(f @ corners[:, 1]) / total, -hy), hy)
        return total, [centre[0] + c * lx - s * ly, centre[1] + s * lx + c * ly]

    def state(self) -> dict[str, Any]:
        """JSON-safe state: the last readings and the noise generator's state."""
        return {"q": self.q.tolist(), "dq": self.dq.tolist(), "ddq": self.ddq.tolist(),
                "rng": self._rng.bit_generator.state, "elapsed": self._elapsed}

    def restore(self, d: dict[str, Any]) -> None:
        """Continue from :meth:`state`'s dict."""
        self.q[:] = d["q"]
        self.dq[:] = d["dq"]
        self.ddq[:] = d["ddq"]
        self._elapsed = float(d.get("elapsed", 0.0))
        self._rng.bit_generator.state = d["rng"]

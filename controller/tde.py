"""Time-delay estimation of the ultra-local model's unknown part F, Eq. (23).

.. math::

    \\hat F(t) = F(t-\\varepsilon) = \\ddot y(t-\\varepsilon) - \\alpha\\,u(t-\\varepsilon)

Sampled-data reading (ε = m·dt, torque held over each period): ``u(t - ε)`` is the torque
applied at sample ``k - m``, and ``ÿ(t - ε)`` the acceleration that torque produced, i.e.
the acceleration reported at the next sample ``k - m + 1`` (a plant like DART reports at
``t_k`` the acceleration of the step just taken). For ``m = 1`` this pairs the current
``ddy`` with the previous torque, which is classic time-delay control (Hsia & Gao 1990).

Before ``m`` samples exist, the missing torques count as 0 and the missing accelerations
as the first one. With ``estimate_ddy`` the acceleration is the backward difference
``(dy_k - dy_{k-1})/dt`` (0 at the first sample).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["TimeDelayEstimator"]


class TimeDelayEstimator:
    """Delay line of accelerations and applied torques giving F̂, Eq. (23).

    Parameters
    ----------
    alpha : (n,) array_like [rad/(s²·N·m)]
        Ultra-local model gain α.
    eps_steps : int
        Delay ε in periods (>= 1).
    dt : float
        Sample period [s].
    estimate_ddy : bool
        Use backward differences of the velocity instead of the measured acceleration.
    """

    def __init__(self, alpha: NDArray[np.float64], eps_steps: int, dt: float,
                 estimate_ddy: bool) -> None:
        self.alpha = np.asarray(alpha, dtype=float)
        self.eps_steps = int(eps_steps)
        self.dt = float(dt)
        self.estimate_ddy = bool(estimate_ddy)
        self.reset()

    def reset(self) -> None:
        """Empty the delay line."""
        m, n = self.eps_steps, self.alpha.shape[0] if self.alpha.ndim else 1
        # ring buffers of the last m accelerations / applied torques; meta = [index of the
        # oldest acceleration, index of the oldest torque, 1 once filled] (shared with the
        # compiled laws, controller._law_kernels)
        self.acc_line = np.zeros((m, n))
        self.tau_line = np.zeros((m, n))
        self.meta = np.zeros(3, dtype=np.int64)
        self._dy_last: NDArray[np.float64] | None = None
        self.F_hat: NDArray[np.float64] = np.zeros(self.alpha.shape)
        self.acc: NDArray[np.float64] = np.zeros(self.alpha.shape)

    def estimate(self, ddy: NDArray[np.float64], dy: NDArray[np.float64]
                 ) -> NDArray[np.float64]:
        """Take this sample's acceleration and return F̂ [rad/s²].

        Parameters
        ----------
        ddy : (n,) ndarray [rad/s²]
            Measured acceleration (ignored when ``estimate_ddy``).
        dy : (n,) ndarray [rad/s]
            Measured velocity.
        """
        if self.estimate_ddy:
            acc = (np.zeros_like(dy) if self._dy_last is None
                   else (dy - self._dy_last) / self.dt)
            self._dy_last = dy.copy()
        else:
            acc = ddy.copy()
        meta = self.meta
        if not meta[2]:  # first sample: fill the line
            self.acc_line[:] = acc
            self.tau_line[:] = 0.0
            meta[2] = 1
        else:  # overwrite the oldest
            self.acc_line[meta[0]] = acc
            meta[0] = (meta[0] + 1) % self.eps_steps
        # oldest entries: a_{k-m+1} and u_{k-m}
        self.acc = acc
        self.F_hat = self.acc_line[meta[0]] - self.alpha * self.tau_line[meta[1]]
        return self.F_hat

    def record(self, u_applied: NDArray[np.float64]) -> None:
        """Store the torque actually applied at this sample [N·m] (after saturation)."""
        meta = self.meta
        self.tau_line[meta[1]] = u_applied
        meta[1] = (meta[1] + 1) % self.eps_steps

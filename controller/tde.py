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

from collections import deque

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
        self._acc: deque[NDArray[np.float64]] = deque(maxlen=self.eps_steps)
        self._tau: deque[NDArray[np.float64]] = deque(maxlen=self.eps_steps)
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
        if not self._acc:  # first sample: fill the line
            for _ in range(self.eps_steps):
                self._acc.append(acc)
                self._tau.append(np.zeros_like(acc))
        else:
            self._acc.append(acc)
        # _acc[0] = a_{k-m+1}; _tau[0] = u_{k-m}
        self.acc = acc
        self.F_hat = self._acc[0] - self.alpha * self._tau[0]
        return self.F_hat

    def record(self, u_applied: NDArray[np.float64]) -> None:
        """Store the torque actually applied at this sample [N·m] (after saturation)."""
        self._tau.append(np.array(u_applied, dtype=float))

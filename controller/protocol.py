"""The one interface every joint controller implements (house style, paper §4)."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["JointController"]


@runtime_checkable
class JointController(Protocol):
    """A decoupled, vectorised joint-space control law sampled every ``dt`` seconds.

    Attributes
    ----------
    dt : float
        Sample period [s]; call :meth:`step` once per period at ``t_k = t_0 + k·dt``.
    n_joints : int
        Number of joints (array length of every argument and of the result).
    """

    dt: float
    n_joints: int

    def reset(self) -> None:
        """Forget all memory (integrals, delayed samples, last time)."""
        ...

    def step(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike, y_ref: ArrayLike,
             dy_ref: ArrayLike, ddy_ref: ArrayLike) -> NDArray[np.float64]:
        """Compute the joint torques for sample time ``t``.

        Parameters
        ----------
        t : float
            Sample time [s]; must advance by ``dt`` from the previous call.
        y, dy, ddy : (n_joints,) array_like
            Measured joint angle [rad], velocity [rad/s], acceleration [rad/s²] (the
            acceleration the plant reports at ``t``, produced by the torque held over the
            previous period).
        y_ref, dy_ref, ddy_ref : (n_joints,) array_like
            Reference angle [rad], velocity [rad/s], acceleration [rad/s²].

        Returns
        -------
        u : (n_joints,) ndarray [N·m]
            Applied (saturated, finite) torque, held until the next sample.

        Raises
        ------
        ControllerError
            Wrong shape, non-finite input, or a time that does not advance by ``dt``.
        """
        ...

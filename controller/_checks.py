"""Run-time input checks of the control laws (private).

:func:`check_joint_array` raises :class:`~controller.errors.ControllerError` naming the
time and the joint. Configuration values are read with :mod:`confcheck.checks`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller.errors import ControllerError

__all__ = ["check_joint_array"]


def check_joint_array(name: str, value: object, n: int, t: float,
                      *, finite: bool = True) -> NDArray[np.float64]:
    """Return a run-time input as a ``(n,)`` float array, or raise.

    Parameters
    ----------
    name : str
        Argument name (``y``, ``dy_ref`` …) for the message.
    value : array_like
        The input.
    n : int
        Number of joints.
    t : float
        Controller time of the call [s] (carried by the error).
    finite : bool
        Also require every entry to be finite.

    Raises
    ------
    ControllerError
        Wrong shape (``joint=None``) or a non-finite entry (``joint`` = its 1-based number).
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ControllerError(f"{name} is not a numeric array: {exc}", time=t) from exc
    if arr.shape != (n,):
        raise ControllerError(f"{name} must have shape ({n},), got {arr.shape}", time=t)
    if finite:
        bad = np.flatnonzero(~np.isfinite(arr))
        if bad.size:
            j = int(bad[0])
            raise ControllerError(f"{name}[{j + 1}] = {float(arr[j])!r} is not finite",
                                  time=t, joint=j + 1)
    return arr

"""Validation helpers shared by the controller configs and laws (private).

Config values are checked with :func:`joint_tuple` (raises
:class:`~controller.errors.ConfigError` naming ``controller.<key>[j]`` with the paper's
1-based joint number); run-time inputs with :func:`check_joint_array` (raises
:class:`~controller.errors.ControllerError` naming the time and the joint).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from controller.errors import ConfigError, ControllerError

__all__ = ["as_float", "check_joint_array", "joint_tuple", "positive_number"]


def joint_tuple(key: str, value: object, n: int | None, *, lower: float = 0.0,
                strict: bool = False, allow_inf: bool = False) -> tuple[float, ...]:
    """Convert a per-joint sequence to a tuple of floats and check every entry.

    Parameters
    ----------
    key : str
        Paper name of the parameter (``Kp``); errors name ``controller.Kp[j]``.
    value : sequence of float
        One value per joint.
    n : int or None
        Expected number of joints; ``None`` accepts any length >= 1.
    lower : float
        Smallest allowed value (inclusive unless ``strict``).
    strict : bool
        Require ``value > lower`` instead of ``value >= lower``.
    allow_inf : bool
        Accept ``+inf`` (e.g. an unlimited torque).

    Returns
    -------
    tuple of float

    Raises
    ------
    ConfigError
        Not a sequence of numbers, wrong length, non-finite or out of range.
    """
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise ConfigError(f"controller.{key}", f"must be a sequence of numbers, got {value!r}")
    out = []
    for j, v in enumerate(value, start=1):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise ConfigError(f"controller.{key}[{j}]", f"must be a number, got {v!r}")
        f = as_float(f"controller.{key}[{j}]", v)
        if math.isnan(f) or (math.isinf(f) and not (allow_inf and f > 0)):
            raise ConfigError(f"controller.{key}[{j}]", f"must be finite, got {f!r}")
        if f < lower or (strict and f <= lower):
            rel = ">" if strict else ">="
            raise ConfigError(f"controller.{key}[{j}]", f"must be {rel} {lower:g}, got {f!r}")
        out.append(f)
    if not out:
        raise ConfigError(f"controller.{key}", "needs at least one joint")
    if n is not None and len(out) != n:
        raise ConfigError(f"controller.{key}", f"must have {n} entries (one per joint), "
                                               f"has {len(out)}")
    return tuple(out)


def as_float(key: str, value: object) -> float:
    """Return a number as a float; an int too large for a float is a ConfigError on ``key``."""
    try:
        return float(value)  # type: ignore[arg-type]
    except OverflowError:
        raise ConfigError(key, f"number too large, got {value!r}") from None


def positive_number(key: str, value: object) -> float:
    """Return ``value`` as a float after checking it is a finite number > 0.

    Raises
    ------
    ConfigError
        Naming ``controller.<key>``.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(f"controller.{key}", f"must be a number, got {value!r}")
    f = as_float(f"controller.{key}", value)
    if not math.isfinite(f) or f <= 0.0:
        raise ConfigError(f"controller.{key}", f"must be a finite number > 0, got {f!r}")
    return f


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

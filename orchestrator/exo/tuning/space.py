"""The search space of ``exocosim tune``: one log-scale factor per gain family per joint type.

Every law gets the same rule: three gain families (the gains that appear in its torque law),
five joint types (left and right joints share a factor), each factor log-uniform over
:data:`FACTOR_RANGE` (one decade below the current default, factor 1, and two above), so 15
dimensions per law. The range reaches two decades up because the common procedure is soft for
a torque-gain PID (stance ``Kp`` ≈ 100 N·m/rad against m·g·h ≈ 700 N·m/rad; a walking PID
needs ×10 or more); the same range is every law's. A candidate's gain of joint ``j`` is
``default_j × factor[family, type(j)]``.

======== ============================================================
law      families (what the factor multiplies)
======== ============================================================
pid      ``Kp``, ``Ki``, ``Kd`` [N·m/rad, N·m/(rad·s), N·m·s/rad]
tde-ipid ``Kp``, ``Ki``, ``Kd`` [1/s², 1/s³, 1/s]
esmc     ``c`` [1/s]; ``K`` = ``E`` and ``eta`` together (K = E + η) [rad/s²];
         ``delta`` [rad/s]
======== ============================================================

TDE-iPIDESMC's ``Kp``, ``Ki``, ``Kd`` cancel out of its torque (Eq. 38), so they are not
searched. α (the nominal inertia shared by all laws) and the torque limits stay fixed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = [
    "FACTOR_RANGE",
    "FAMILIES",
    "JOINT_TYPES",
    "default_gains",
    "gains_of",
    "param_names",
]

JOINT_TYPES: dict[str, tuple[int, int]] = {
    "ankle_roll": (1, 10), "ankle_pitch": (2, 9), "knee": (3, 8), "hip_pitch": (4, 7),
    "hip_roll": (5, 6)}
"""Joint type → its right and left joint (paper numbering 1…10)."""

FAMILIES: dict[str, dict[str, tuple[str, ...]]] = {
    "pid": {"Kp": ("Kp",), "Ki": ("Ki",), "Kd": ("Kd",)},
    "tde-ipid": {"Kp": ("Kp",), "Ki": ("Ki",), "Kd": ("Kd",)},
    "tde-ipidesmc": {"c": ("c",), "K": ("E", "eta"), "delta": ("delta",)},
}
"""Law → gain family → the config keys its factor multiplies."""

FACTOR_RANGE: tuple[float, float] = (0.1, 100.0)
"""Bounds of every factor [-] (log-uniform; the default is 1; the same for every law)."""

_SIGNIFICANT = 6  # digits kept in a candidate's gains (the same numbers go to tuned.toml)


def param_names(kind: str) -> list[str]:
    """Optuna parameter names ``<family>_<joint type>`` of a law, in a fixed order."""
    return [f"{fam}_{jt}" for fam in FAMILIES[kind] for jt in JOINT_TYPES]


def default_gains(kind: str, config: Any) -> dict[str, list[float]]:
    """The law's searched gains in ``config`` (``make_config``'s result): key → 10 values."""
    return {key: [float(v) for v in getattr(config, key)]
            for keys in FAMILIES[kind].values() for key in keys}


def _round(x: float) -> float:
    if x == 0.0 or not math.isfinite(x):
        return x
    return round(x, _SIGNIFICANT - 1 - math.floor(math.log10(abs(x))))


def gains_of(kind: str, defaults: Mapping[str, list[float]],
             factors: Mapping[str, float]) -> dict[str, list[float]]:
    """Per-joint gains (the ``[controller]`` overrides) of a candidate.

    Parameters
    ----------
    kind : str
        The law.
    defaults : mapping
        :func:`default_gains`.
    factors : mapping
        ``<family>_<joint type>`` → factor [-] (missing = 1).

    Returns
    -------
    dict
        Config key → 10 gains, rounded to 6 significant digits.
    """
    n = len(next(iter(defaults.values())))
    out = {}
    for fam, keys in FAMILIES[kind].items():
        scale = np.ones(n)
        for jt, joints in JOINT_TYPES.items():
            for j in joints:
                if j <= n:
                    scale[j - 1] = float(factors.get(f"{fam}_{jt}", 1.0))
        for key in keys:
            out[key] = [_round(float(d * s)) for d, s in zip(defaults[key], scale)]
    return out

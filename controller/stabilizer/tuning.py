"""The default exoskeleton tuning as explicit ``make_controller`` overrides (compatibility).

The walking tuning that used to live in ``controller/walking.toml`` is now the one default
of every exoskeleton controller (``controller/tuning.toml`` ``[exoskeleton]``, applied by
:func:`controller.make_controller` for 10 joints). :func:`walking_overrides` is kept for
callers that pass the tuning explicitly (e.g. ``benchmarks/bench_walk.py``); it returns the
default's paper-named values, so passing them changes nothing.
"""

from __future__ import annotations

from typing import Any

from controller.config import TDEiPIDConfig, TDEiPIDESMCConfig
from controller.factory import make_config

__all__ = ["walking_overrides"]


def walking_overrides(kind: str, *, dt: float = 1e-3) -> dict[str, Any]:
    """The default 10-joint tuning of law ``kind`` as per-joint overrides.

    Parameters
    ----------
    kind : {"pid", "tde-ipid", "tde-ipidesmc"}
    dt : float
        Sample period [s] (the tuning itself does not depend on it).

    Returns
    -------
    dict
        ``Kp``, ``Ki``, ``Kd`` (torque gains [N·m/rad, N·m/(rad·s), N·m·s/rad] for ``pid``,
        error-dynamics gains [1/s², 1/s³, 1/s] otherwise), for the TDE laws ``alpha``
        [rad/(s²·N·m)], for ESMC ``c`` [1/s], ``E``, ``eta`` [rad/s²], ``delta`` [rad/s] —
        per-joint lists equal to :func:`controller.make_config`'s defaults.
    """
    cfg = make_config(kind, dt=dt)
    keys = ["Kp", "Ki", "Kd"]
    if isinstance(cfg, TDEiPIDConfig):
        keys.append("alpha")
    if isinstance(cfg, TDEiPIDESMCConfig):
        keys += ["c", "E", "eta", "delta"]
    return {k: list(getattr(cfg, k)) for k in keys}

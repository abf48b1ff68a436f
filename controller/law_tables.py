"""Per-law gain tables of a tuning file: ``[exoskeleton.<law>]`` (written by ``exocosim tune``).

A tuning file in the format of ``controller/tuning.toml`` may hold, under a section, one
table per law with paper-named gains that replace the ones the procedure derives::

    [exoskeleton.pid]
    Kp = [...]   # 10 values [N·m/rad], paper joint order
    Ki = [...]
    Kd = [...]

    [exoskeleton.tde-ipidesmc]
    c = [...]
    E = [...]
    eta = [...]
    delta = [...]

The table acts like ``[controller]`` overrides *beneath* the scenario's own: a scenario value
of the same key wins. A table may name the plant preset it was tuned on,
``actuators = "harmonic-drive"`` (:data:`plant_fmu.actuators.PRESETS`); a table without it
was tuned on the ``ideal`` plant (:func:`tuned_on`).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from confcheck import ConfigError
from confcheck.checks import per_joint

__all__ = ["LAW_KEYS", "law_overrides", "tuned_on"]

LAW_KEYS: tuple[str, ...] = ("Kp", "Ki", "Kd", "c", "E", "eta", "delta")
"""Keys a per-law table may hold (scalars or one value per joint)."""
PRESET_KEY = "actuators"
"""Key of a per-law table naming the actuator preset it was tuned on."""


def tuned_on(section: Mapping[str, object], kind: str) -> str | None:
    """The actuator preset ``section[kind]``'s gains were tuned on (``"ideal"`` when the
    table does not say), or ``None`` when the section has no table for ``kind``."""
    table = section.get(kind)
    if not isinstance(table, Mapping):
        return None
    return str(table.get(PRESET_KEY, "ideal"))


def law_overrides(section: Mapping[str, object], kind: str, n_joints: int,
                  where: str) -> dict[str, list[float]]:
    """The validated gains of ``section[kind]`` (``{}`` when the section has no such table).

    Parameters
    ----------
    section : mapping
        A tuning-file section (``[exoskeleton]`` or ``[generic]``).
    kind : str
        The law (``pid``, ``tde-ipid``, ``tde-ipidesmc``).
    n_joints : int
        Joints [-] every list must have.
    where : str
        Location named in errors (``<file>:exoskeleton``).

    Raises
    ------
    ConfigError
        The table is not a table, holds an unknown key, a list of the wrong length (a file
        for another joint count) or a value that is not a finite number >= 0.
    """
    table = section.get(kind)
    if table is None:
        return {}
    key0 = f"{where}.{kind}"
    if not isinstance(table, Mapping):
        raise ConfigError(key0, f"must be a table of gains, got {table!r}")
    unknown = sorted(set(table) - set(LAW_KEYS) - {PRESET_KEY})
    if unknown:
        raise ConfigError(f"{key0}.{unknown[0]}", f"unknown gain; known: {', '.join(LAW_KEYS)}")
    out: dict[str, list[float]] = {}
    for key, value in table.items():
        if key == PRESET_KEY:
            if not isinstance(value, str):
                raise ConfigError(f"{key0}.{key}", f"must be a preset name, got {value!r}")
            continue
        arr = per_joint(f"{key0}.{key}", value, n_joints)
        if not (np.isfinite(arr).all() and (arr >= 0.0).all()):
            raise ConfigError(f"{key0}.{key}", "must be finite numbers >= 0")
        out[key] = [float(v) for v in arr]
    return out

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
of the same key wins. The packaged file has no such tables, so its procedure is unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from confcheck import ConfigError
from confcheck.checks import per_joint

__all__ = ["LAW_KEYS", "law_overrides"]

LAW_KEYS: tuple[str, ...] = ("Kp", "Ki", "Kd", "c", "E", "eta", "delta")
"""Keys a per-law table may hold (scalars or one value per joint)."""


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
    unknown = sorted(set(table) - set(LAW_KEYS))
    if unknown:
        raise ConfigError(f"{key0}.{unknown[0]}", f"unknown gain; known: {', '.join(LAW_KEYS)}")
    out: dict[str, list[float]] = {}
    for key, value in table.items():
        arr = per_joint(f"{key0}.{key}", value, n_joints)
        if not (np.isfinite(arr).all() and (arr >= 0.0).all()):
            raise ConfigError(f"{key0}.{key}", "must be finite numbers >= 0")
        out[key] = [float(v) for v in arr]
    return out

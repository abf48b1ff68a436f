"""Walking tuning of the joint controllers (``controller/walking.toml``), as overrides.

One procedure for PID, TDE-iPID and TDE-iPIDESMC (see the comments in the TOML file): the
same nominal inertia ``Mbar`` (α = 1/Mbar) sized against the coupled TDE stability
condition, the same error-dynamics polynomial :math:`(p+\\lambda)(p+\\mu)(p+\\lambda_i)`,
PID gains = Mbar × the error-dynamics gains, ESMC poles μ and λ inside its boundary layer.
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from controller.errors import ConfigError

__all__ = ["WALKING_TOML", "error_gains", "load_walking_tuning", "walking_overrides"]

WALKING_TOML = Path(__file__).resolve().parents[1] / "walking.toml"
"""Path of the walking tuning file."""


@lru_cache(maxsize=1)
def load_walking_tuning() -> dict[str, Any]:
    """The ``[walking]`` table of :data:`WALKING_TOML` (cached).

    Raises
    ------
    ConfigError
        Missing table or keys, or values of the wrong shape (the key names it).
    """
    data = tomllib.loads(WALKING_TOML.read_text(encoding="utf-8"))
    table = data.get("walking")
    if not isinstance(table, dict):
        raise ConfigError("walking", f"missing [walking] table in {WALKING_TOML}")
    for key in ("Mbar", "bandwidth", "slow_pole", "integral_pole", "E", "eta"):
        if key not in table:
            raise ConfigError(f"walking.{key}", f"missing in {WALKING_TOML}")
    mbar = np.asarray(table["Mbar"], dtype=float)
    if mbar.shape != (10,) or not np.all(mbar > 0):
        raise ConfigError("walking.Mbar", "must be 10 positive numbers [kg·m²]")
    return table


def error_gains(lam: float, mu: float, lam_i: float) -> tuple[float, float, float]:
    """``(Kp, Ki, Kd)`` of :math:`(p+\\lambda)(p+\\mu)(p+\\lambda_i)` [1/s², 1/s³, 1/s]."""
    return lam * mu + lam * lam_i + mu * lam_i, lam * mu * lam_i, lam + mu + lam_i


def walking_overrides(kind: str) -> dict[str, Any]:
    """``make_controller`` overrides of the walking tuning for law ``kind``.

    Parameters
    ----------
    kind : {"pid", "tde-ipid", "tde-ipidesmc"}

    Returns
    -------
    dict
        ``alpha``, ``Kp``, ``Ki``, ``Kd`` (torque gains for ``pid``) and for ESMC ``c``,
        ``E``, ``eta``, ``delta`` — per-joint lists.
    """
    t = load_walking_tuning()
    mbar = np.asarray(t["Mbar"], dtype=float)
    lam = float(t["bandwidth"])
    mu = float(t["slow_pole"])
    Kp, Ki, Kd = error_gains(lam, mu, float(t["integral_pole"]))
    n = mbar.size
    ov: dict[str, Any] = {"alpha": list(1.0 / mbar)}
    if kind == "pid":
        ov.update(Kp=list(mbar * Kp), Ki=list(mbar * Ki), Kd=list(mbar * Kd))
        return ov
    ov.update(Kp=[Kp] * n, Ki=[Ki] * n, Kd=[Kd] * n)
    if kind == "tde-ipidesmc":
        E = np.full(n, float(t["E"]))
        eta = np.full(n, float(t["eta"]))
        # inside the boundary layer (p + c)(p + (E + eta)/delta) e = 0: poles mu, lambda
        ov.update(c=[mu] * n, E=list(E), eta=list(eta), delta=list((E + eta) / lam))
    return ov

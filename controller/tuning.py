"""The default tuning procedure, shared by all three laws (data in ``tuning.toml``).

One closed-loop bandwidth λ [rad/s] per joint and two pole ratios set every gain, and all
laws use the same nominal inertia :math:`\\bar M = 1/\\alpha`:

- TDE-iPID, error dynamics :math:`\\ddot e + K_D\\dot e + K_p e + K_I\\int e = 0` with
  the poles :math:`-\\lambda`, :math:`-\\mu = -r_s\\lambda`,
  :math:`-\\lambda_i = -r_i\\lambda` (``slow_pole_ratio`` r_s, ``integral_pole_ratio``
  r_i; :func:`error_gains`; r_s = r_i = 1 is the triple pole of :func:`ipid_gains`).
- PID: the same polynomial on the nominal inertia, gains times :math:`\\bar M`.
- TDE-iPIDESMC: surface :math:`c = \\mu`; the boundary layer's linear gain
  :math:`(E+\\eta)/\\Delta = r\\lambda` (``s_pole_ratio`` r), so inside the layer
  :math:`(p+\\mu)(p+r\\lambda)\\,e = 0` (:func:`esmc_surface`).
- α: for the exoskeleton the stored ``Mbar`` of ``[exoskeleton]``, sized on the coupled
  TDE stability condition (see ``tuning.toml``); the per-joint condition
  ``alpha > 1/(2 min M_ii)`` is the (necessary) check. ``[generic]``: ``alpha`` given.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from confcheck import ConfigError
from confcheck.checks import number

__all__ = ["COMMON", "MODELS", "TUNING_FILE", "error_gains", "esmc_surface", "ipid_gains",
           "load_tuning", "packaged_presets", "preset_tuning", "section_value"]

TUNING_FILE = "tuning.toml"
"""Name of the packaged default-tuning file (in the :mod:`controller` package)."""

COMMON = "common"
"""The ``tuning`` value naming the common procedure alone: the packaged file without its
per-law gain tables (``[exoskeleton.pid]`` …), the same rule for all three laws."""

MODELS: tuple[str, ...] = ("exoskeleton", "generic")
"""The plant models, each with its section of the tuning file: ``exoskeleton`` (10 joints,
nominal model :class:`~plant_fmu.params.ExoParams`) and ``generic`` (any plant)."""


def packaged_presets() -> tuple[str, ...]:
    """Actuator presets with packaged gains: ``ideal`` (``controller/tuning.toml``) and each
    ``controller/tuning_<preset>.toml``, sorted after ``ideal``."""
    names = sorted(f.name[len("tuning_"):-len(".toml")]
                   for f in resources.files("controller").iterdir()
                   if f.name.startswith("tuning_") and f.name.endswith(".toml"))
    return ("ideal", *names)


def preset_tuning(actuators: str) -> str | None:
    """The packaged tuning file of actuator preset ``actuators``,
    ``controller/tuning_<preset>.toml`` (its per-law tables tuned on that plant), or
    ``None`` when there is none (the ``ideal`` plant's is ``controller/tuning.toml``)."""
    if actuators == "ideal":
        return None
    f = resources.files("controller").joinpath(f"tuning_{actuators}.toml")
    return str(f) if f.is_file() else None


def load_tuning(path: str | Path | None = None) -> dict[str, dict[str, object]]:
    """Read the tuning TOML (default: the packaged ``controller/tuning.toml``).

    ``path`` = :data:`COMMON` (``"common"``) reads the packaged file without its per-law gain
    tables (a section's sub-tables, :mod:`controller.law_tables`): the common pole-placement
    procedure of all three laws.

    Returns
    -------
    dict
        ``{"exoskeleton": {...}, "generic": {...}}`` with the file's values.

    Raises
    ------
    ConfigError
        A section is missing or the file is not valid TOML (the source is the file).
    OSError
        The file cannot be read.
    """
    common = isinstance(path, str) and path == COMMON
    if path is None or common:
        text = resources.files("controller").joinpath(TUNING_FILE).read_text("utf-8")
        where = f"controller/{TUNING_FILE}"
    else:
        text = Path(path).read_text("utf-8")
        where = str(path)
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("tuning", f"not valid TOML: {exc}", source=where) from exc
    for section in MODELS:
        if not isinstance(data.get(section), dict):
            raise ConfigError(f"tuning.{section}", "section missing", source=where)
    return {s: {k: v for k, v in data[s].items() if not (common and isinstance(v, dict))}
            for s in MODELS}


def ipid_gains(bandwidth: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                               NDArray[np.float64]]:
    """iPID error-dynamics gains with a triple pole at ``-bandwidth``.

    Parameters
    ----------
    bandwidth : array_like [rad/s]
        λ per joint (> 0).

    Returns
    -------
    Kp : ndarray [1/s²]
        :math:`3\\lambda^2`.
    Ki : ndarray [1/s³]
        :math:`\\lambda^3`.
    Kd : ndarray [1/s]
        :math:`3\\lambda`.
    """
    lam = _positive("bandwidth", bandwidth)
    with np.errstate(over="ignore"):  # an overflowing gain is refused by the config
        return 3.0 * lam ** 2, lam ** 3, 3.0 * lam


def error_gains(bandwidth: ArrayLike, slow_pole_ratio: ArrayLike = 1.0,
                integral_pole_ratio: ArrayLike = 1.0
                ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Error-dynamics gains of :math:`(p+\\lambda)(p+\\mu)(p+\\lambda_i)`.

    Parameters
    ----------
    bandwidth : array_like [rad/s]
        Fast pole λ per joint (> 0).
    slow_pole_ratio, integral_pole_ratio : array_like [-]
        :math:`\\mu/\\lambda` and :math:`\\lambda_i/\\lambda` (> 0; 1 and 1: triple pole).

    Returns
    -------
    Kp : ndarray [1/s²]
        :math:`\\lambda\\mu + \\lambda\\lambda_i + \\mu\\lambda_i`.
    Ki : ndarray [1/s³]
        :math:`\\lambda\\mu\\lambda_i`.
    Kd : ndarray [1/s]
        :math:`\\lambda + \\mu + \\lambda_i`.
    """
    lam = _positive("bandwidth", bandwidth)
    with np.errstate(over="ignore"):  # an overflowing gain is refused by the config
        mu = lam * _positive("slow_pole_ratio", slow_pole_ratio)
        lam_i = lam * _positive("integral_pole_ratio", integral_pole_ratio)
        return lam * mu + lam * lam_i + mu * lam_i, lam * mu * lam_i, lam + mu + lam_i


def esmc_surface(bandwidth: ArrayLike, E: ArrayLike, eta: ArrayLike,
                 s_pole_ratio: ArrayLike, slow_pole_ratio: ArrayLike = 1.0
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Sliding surface and boundary layer of the default ESMC tuning.

    Parameters
    ----------
    bandwidth : array_like [rad/s]
        λ per joint.
    E, eta : array_like [rad/s²]
        Estimation-error bound and reaching rate (K = E + η).
    s_pole_ratio : array_like [-]
        Boundary-layer pole in units of λ.
    slow_pole_ratio : array_like [-]
        Surface pole μ in units of λ (1: ``c = λ``).

    Returns
    -------
    c : ndarray [1/s]
        :math:`c = \\mu`.
    delta : ndarray [rad/s]
        :math:`\\Delta = (E + \\eta)/(r\\lambda)`.
    """
    lam = _positive("bandwidth", bandwidth)
    ratio = _positive("s_pole_ratio", s_pole_ratio)
    K = np.asarray(E, dtype=float) + _positive("eta", eta)
    with np.errstate(over="ignore"):
        return lam * _positive("slow_pole_ratio", slow_pole_ratio), K / (ratio * lam)


def _positive(key: str, value: ArrayLike) -> NDArray[np.float64]:
    """``value`` as a 1-D float array of finite numbers > 0 (``controller.<key>[j]``)."""
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    for j, v in enumerate(arr, start=1):
        number(f"controller.{key}" if arr.size == 1 else f"controller.{key}[{j}]", v,
               lower=0.0, strict=True)
    return arr


def section_value(section: Mapping[str, object], key: str, where: str) -> object:
    """Value of ``key`` in a tuning section, or ConfigError naming ``where.key``."""
    if key not in section:
        raise ConfigError(f"{where}.{key}", "missing from the tuning file")
    return section[key]

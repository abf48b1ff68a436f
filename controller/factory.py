"""Build a joint controller by name with the default tuning and scenario overrides."""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from confcheck import ConfigError
from confcheck.checks import choice, integer, joint_tuple, per_joint, reject_unknown
from controller.config import PIDConfig, TDEiPIDConfig, TDEiPIDESMCConfig
from controller.kinds import KINDS
from controller.law_tables import law_overrides
from controller.nominal import min_joint_inertia, tde_coupling_number
from controller.pid import PIDController
from controller.protocol import JointController
from controller.tde_ipid import TDEiPIDController
from controller.tde_ipidesmc import TDEiPIDESMCController
from controller.tuning import MODELS, error_gains, esmc_surface, load_tuning, section_value
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = ["KINDS", "MODELS", "OVERRIDE_KEYS", "make_config", "make_controller"]


_PROCEDURE_KEYS = ("bandwidth", "alpha_margin", "s_pole_ratio")
_PAPER_KEYS = ("Kp", "Ki", "Kd", "alpha", "c", "E", "eta", "delta", "tau_max", "eps_steps",
               "estimate_ddy", "tde_window")
OVERRIDE_KEYS: tuple[str, ...] = _PROCEDURE_KEYS + _PAPER_KEYS
"""Keys an ``overrides`` mapping may hold (besides ``type``), each a scalar or per-joint list.

Procedure inputs (``bandwidth`` [rad/s], ``alpha_margin`` [-], ``s_pole_ratio`` [-]) re-derive
the gains (for the exoskeleton ``alpha_margin`` m scales the stored Mbar by its sizing
margin / m);
paper-named values replace the derived ones. Keys a law does not use are
accepted and have no effect (so one ``[controller]`` table serves all three kinds)."""


@lru_cache(maxsize=8)
def _kappa(params: ExoParams, mbar: tuple[float, ...]) -> float:
    """Coupled TDE number κ of ``mbar`` on the nominal swing model of ``params`` (cached)."""
    return tde_coupling_number(params, 1.0 / np.asarray(mbar))


def step_scales(dt: float, tuned_step: float, kappa_max: float, kappa: float
                ) -> tuple[float, float]:
    """(Mbar factor, pole factor) for sample period ``dt`` (see ``tuning.toml``).

    On a stance leg the TDE laws act like a PID with P = Mbar·Kd/dt, I = Mbar·Kp/dt,
    D = Mbar/dt (stable only if Kp/Kd < Mbar/(J·dt)): Mbar grows with ``dt / tuned_step``
    as far as the coupled number allows (``kappa`` · factor ≤ ``kappa_max``), and the
    error-dynamics poles shrink by what Mbar could not follow. ``dt <= tuned_step``: (1, 1).

    Parameters
    ----------
    dt, tuned_step : float [s]
    kappa_max : float [-]
    kappa : float [-]
        κ of the unscaled Mbar on the nominal model.
    """
    ratio = max(float(dt) / float(tuned_step), 1.0)
    m = min(ratio, max(float(kappa_max) / float(kappa), 1.0))
    return m, m / ratio


@lru_cache(maxsize=8)
def _model_checks(params: ExoParams, mbar: tuple[float, ...]) -> tuple[float, float]:
    """(min over joints of 2 min M_ii / Mbar_i, κ) of ``mbar`` on the nominal swing model.

    Cached: the posture grid takes ~0.2 s.
    """
    ratio = float(np.min(2.0 * min_joint_inertia(params) / np.asarray(mbar)))
    return ratio, tde_coupling_number(params, 1.0 / np.asarray(mbar))


def _exo_mbar(section: dict[str, object], ov: dict[str, object],
              params: ExoParams | None, where: str, dt: float = 1e-3
              ) -> tuple[NDArray[np.float64], float]:
    """Nominal inertia [kg·m²] of the ``[exoskeleton]`` section and the pole factor.

    Mbar: the stored one scaled by ``alpha_margin``, by κ(default)/κ(model) for a nominal
    model other than ``ExoParams()`` (the wearer's legs), and by the sample-period factor
    of :func:`step_scales` (poles: the returned factor).

    Raises
    ------
    ConfigError
        Bad ``alpha_margin``, or a Mbar that fails the stability checks on ``params``.
    """
    mbar = per_joint(f"{where}.Mbar", section_value(section, "Mbar", where), N_JOINTS)
    if not np.all(mbar > 0.0):
        raise ConfigError(f"{where}.Mbar", "must be > 0 [kg·m²]")
    sized = float(per_joint(f"{where}.alpha_margin",
                            section_value(section, "alpha_margin", where), 1)[0])
    if "alpha_margin" in ov:
        margin = float(per_joint("controller.alpha_margin", ov["alpha_margin"], 1)[0])
        if not margin > 1.0:
            raise ConfigError("controller.alpha_margin", f"must be > 1, got {margin!r}")
        mbar = mbar * (sized / margin)
    kappa_max = float(per_joint(f"{where}.kappa_max", section.get("kappa_max", 2.0 / sized), 1)[0])
    tuned = float(per_joint(f"{where}.tuned_step", section.get("tuned_step", dt), 1)[0])
    kappa = 2.0 / sized if "alpha_margin" not in ov else 2.0 / margin
    if params is not None and params != ExoParams():
        stored = tuple(mbar)
        mbar = mbar * (_kappa(ExoParams(), stored) / _kappa(params, stored))
    try:  # a bad dt is refused later by the law's config, naming controller.dt
        h = float(dt)
    except (TypeError, ValueError, OverflowError):
        h = tuned
    m, pole = step_scales(h if np.isfinite(h) and h > 0.0 else tuned, tuned, kappa_max, kappa)
    mbar = mbar * m
    if params is not None and params != ExoParams():
        ratio, kappa = _model_checks(params, tuple(mbar))
        if not (ratio > 1.0 and kappa < 2.0):
            raise ConfigError("controller.alpha", f"the default Mbar is not TDE-stable on this "
                                                  f"nominal model (2 min M_ii / Mbar = "
                                                  f"{ratio:.3g} must be > 1, coupled kappa = "
                                                  f"{kappa:.3g} must be < 2); give alpha")
    return mbar, pole


def _model_and_joints(model: str | None, n_joints: int | None) -> tuple[str, int]:
    """The plant model and its number of joints from what the caller said.

    No model: the exoskeleton when no ``n_joints`` is given either, else a generic plant of
    ``n_joints`` joints.
    """
    if model is None:
        model = "exoskeleton" if n_joints is None else "generic"
    choice("controller.model", model, MODELS)
    if n_joints is None:
        if model != "exoskeleton":
            raise ConfigError("controller.n_joints", "a generic plant needs its n_joints")
        return model, N_JOINTS
    n = integer("controller.n_joints", n_joints, lower=1)
    if model == "exoskeleton" and n != N_JOINTS:
        raise ConfigError("controller.n_joints", f"the exoskeleton has {N_JOINTS} joints, "
                                                 f"got {n}")
    return model, n


def make_config(kind: str, *, dt: float, n_joints: int | None = None, model: str | None = None,
                overrides: Mapping[str, object] | None = None,
                params: ExoParams | None = None, tuning: str | Path | None = None
                ) -> PIDConfig | TDEiPIDConfig | TDEiPIDESMCConfig:
    """The validated configuration :func:`make_controller` would use (same arguments)."""
    choice("controller.type", kind, KINDS)
    model, n = _model_and_joints(model, n_joints)
    exo = model == "exoskeleton"
    ov = dict(overrides or {})
    if "type" in ov and ov.pop("type") != kind:
        raise ConfigError("controller.type", "overrides name a different controller type")
    reject_unknown("controller", ov, OVERRIDE_KEYS)
    if params is not None and not exo:
        raise ConfigError("controller.model", "a nominal ExoParams model is the exoskeleton's; "
                                              f"model = {model!r}")
    section = load_tuning(tuning)[model]
    where = f"tuning.{model}"
    # a tuning file's per-law table ([exoskeleton.<kind>]) lies beneath the scenario's values
    ov = {**law_overrides(section, kind, n, f"{tuning or 'tuning'}:{model}"), **ov}

    def value(key: str) -> object:
        return ov[key] if key in ov else section_value(section, key, where)

    def joints(key: str, given: object) -> NDArray[np.float64]:
        return per_joint(f"controller.{key}", given, n)

    lam = joints("bandwidth", value("bandwidth"))
    pole = 1.0
    r_slow = per_joint(f"{where}.slow_pole_ratio",
                       section_value(section, "slow_pole_ratio", where), n)
    r_int = per_joint(f"{where}.integral_pole_ratio",
                      section_value(section, "integral_pole_ratio", where), n)
    if "alpha" in ov or not exo:
        alpha = joints("alpha", value("alpha"))
        with np.errstate(divide="ignore"):  # alpha <= 0 is refused below
            m_bar = 1.0 / alpha  # [kg·m²]
    else:
        m_bar, pole = _exo_mbar(section, ov, params, where, dt)
        alpha = 1.0 / m_bar
        if "bandwidth" not in ov:
            lam = lam * pole
    if "tau_max" in ov or not exo:
        tau_max = joints("tau_max", value("tau_max"))
    else:
        tau_max = np.asarray((params if params is not None else ExoParams()).tau_max)
    alpha = np.asarray(joint_tuple("controller.alpha", tuple(alpha), n, lower=0.0, strict=True))
    Kp, Ki, Kd = error_gains(lam, r_slow, r_int)
    gains = {"Kp": Kp, "Ki": Ki, "Kd": Kd}
    if kind == "pid":  # same nominal inertia as the model-free laws
        with np.errstate(over="ignore"):  # an overflowing gain is refused by the config
            gains = {k: m_bar * v for k, v in gains.items()}
    for key in ("Kp", "Ki", "Kd"):
        if key in ov:
            gains[key] = joints(key, ov[key])
    common = {"dt": dt, "tau_max": tuple(tau_max), **{k: tuple(v) for k, v in gains.items()}}
    if kind == "pid":
        return PIDConfig(**common)
    tde = {"alpha": tuple(alpha), "eps_steps": value("eps_steps"),
           "estimate_ddy": value("estimate_ddy"),
           # [s]; a tuning file written before the key existed has none: no window
           "tde_window": ov.get("tde_window", section.get("tde_window", 0.0))}
    if kind == "tde-ipid":
        return TDEiPIDConfig(**common, **tde)
    E = joints("E", value("E"))
    eta = joints("eta", value("eta"))
    c, delta = esmc_surface(lam, E, eta, joints("s_pole_ratio", value("s_pole_ratio")), r_slow)
    if "c" in ov:
        c = joints("c", ov["c"])
    if "delta" in ov:
        delta = joints("delta", ov["delta"])
    return TDEiPIDESMCConfig(**common, **tde, c=tuple(c), E=tuple(E), eta=tuple(eta),
                             delta=tuple(delta))


def make_controller(kind: str, *, dt: float, n_joints: int | None = None,
                    model: str | None = None, overrides: Mapping[str, object] | None = None,
                    params: ExoParams | None = None,
                    tuning: str | Path | None = None) -> JointController:
    """Build one of the three joint controllers with the default tuning.

    Parameters
    ----------
    kind : {"pid", "tde-ipid", "tde-ipidesmc"}
        The law (``controller.type``).
    dt : float
        Sample period [s].
    n_joints : int, optional
        Number of joints (the exoskeleton's 10 when not given).
    model : {"exoskeleton", "generic"}, optional
        The plant, which picks the section of the tuning file: ``exoskeleton`` is the one
        default of every exoskeleton scenario (α = 1/Mbar with the stored Mbar sized on the
        coupled TDE stability condition, poles (200, 10, 2) rad/s, torque limits from
        ``params.tau_max``), ``generic`` any other plant (give its ``alpha``). Default: the
        exoskeleton when ``n_joints`` is not given either, else generic.
    overrides : mapping, optional
        Scenario values (:data:`OVERRIDE_KEYS`), each a scalar or a per-joint list.
        For ``pid``, ``Kp``/``Ki``/``Kd`` are torque gains ([N·m/rad], [N·m/(rad·s)],
        [N·m·s/rad]); for the model-free laws, error-dynamics gains ([1/s²], [1/s³], [1/s]).
    params : ExoParams, optional
        Nominal model for the 10-joint defaults (default ``ExoParams()``): torque limits,
        and for a model other than ``ExoParams()`` a check that the stored Mbar still meets
        ``alpha > 1/(2 min M_ii)`` and the coupled κ < 2 on its swing legs.
    tuning : str or pathlib.Path, optional
        A tuning file in the format of ``controller/tuning.toml`` (default: the packaged
        one), e.g. the ``tuned.toml`` of ``exocosim tune``; its per-law table
        ``[exoskeleton.<kind>]`` (:mod:`controller.law_tables`) replaces derived gains
        beneath ``overrides``.

    Returns
    -------
    JointController

    Raises
    ------
    ConfigError
        Unknown kind (key ``controller.type``), a model without its number of joints
        (``controller.n_joints``), unknown override, or a bad value (the key names it, e.g.
        ``controller.Kp[3]``); ``controller.alpha`` when the default Mbar fails the
        stability checks on ``params``.
    """
    config = make_config(kind, dt=dt, n_joints=n_joints, model=model, overrides=overrides,
                         params=params, tuning=tuning)
    if isinstance(config, TDEiPIDESMCConfig):
        return TDEiPIDESMCController(config)
    if isinstance(config, TDEiPIDConfig):
        return TDEiPIDController(config)
    return PIDController(config)

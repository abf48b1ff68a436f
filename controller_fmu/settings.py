"""The controller FMU's parameters as validated configuration objects, and back.

:meth:`ControllerSettings.from_parameters` turns FMU parameter values (by variable name,
:mod:`controller_fmu.variables`) into the objects the controller is built from;
:meth:`ControllerSettings.to_parameters` is its inverse (used to write an SSP parameter set).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from confcheck import ConfigError
from controller.factory import KINDS
from controller.gait.config import GaitConfig
from controller.stabilizer.config import StabilizerConfig
from controller.tuning import packaged_presets
from controller_fmu.variables import (
    NOMINAL_KEYS,
    OPTIONAL_ZERO,
    STABILIZER_OPTIONAL_ZERO,
    STABILIZER_PRESET_DEFAULT,
    VARIABLES,
    stabilizer_none,
)
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = ["OVERRIDE_PARAMETERS", "ControllerSettings"]

OVERRIDE_PARAMETERS: tuple[str, ...] = ("bandwidth", "alpha_margin", "s_pole_ratio")
"""Scalar ``[controller]`` overrides the FMU takes as ``controller.<key>`` (0 = tuning
default)."""


@dataclass(frozen=True, kw_only=True)
class ControllerSettings:
    """Everything the controller FMU is built from.

    Attributes
    ----------
    controller_type : str
        ``pid``, ``tde-ipid`` or ``tde-ipidesmc``.
    dt : float
        Sample period = communication step [s].
    params : ExoParams
        Nominal model.
    gait : GaitConfig
    stabilizer : StabilizerConfig
    overrides : mapping
        Scalar law overrides (:data:`OVERRIDE_PARAMETERS`) that differ from the defaults.
    actuators : str
        Actuator preset of the plant the law's packaged gains were tuned on
        (:func:`controller.tuning.packaged_presets`, :func:`~controller.tuning.preset_tuning`);
        it also resolves the stabiliser's ``T_attitude = None``
        (:meth:`~controller.stabilizer.config.StabilizerConfig.for_actuators`).
    """

    controller_type: str = "tde-ipidesmc"
    dt: float = 1e-3
    params: ExoParams = field(default_factory=ExoParams)
    gait: GaitConfig = field(default_factory=GaitConfig)
    stabilizer: StabilizerConfig = field(default_factory=StabilizerConfig)
    overrides: Mapping[str, float] = field(default_factory=dict)
    actuators: str = "ideal"

    def __post_init__(self) -> None:
        if self.controller_type not in KINDS:
            raise ConfigError("controller_type", f"unknown controller {self.controller_type!r};"
                                                 f" choose one of {', '.join(KINDS)}")
        if not (isinstance(self.dt, float) and 0.0 < self.dt < 1.0):
            raise ConfigError("dt", f"must be a sample period in (0, 1) s, got {self.dt!r}")
        if self.actuators not in packaged_presets():
            raise ConfigError("actuators", f"no packaged gains for actuator preset "
                                           f"{self.actuators!r}; choose one of "
                                           f"{', '.join(packaged_presets())}")
        unknown = sorted(set(self.overrides) - set(OVERRIDE_PARAMETERS))
        if unknown:
            raise ConfigError(f"controller.{unknown[0]}", "not a scalar override the FMU "
                                                          "takes")

    @classmethod
    def from_parameters(cls, values: Mapping[str, Any]) -> ControllerSettings:
        """Build from FMU parameter values by name (missing names: the start values).

        Raises
        ------
        ConfigError
            An unknown name or a value the configuration classes reject (naming it).
        """
        start = {v.name: v.start for v in VARIABLES if v.causality == "parameter"}
        unknown = sorted(set(values) - set(start))
        if unknown:
            raise ConfigError(unknown[0], "not a parameter of the controller FMU")
        p = {**start, **values}
        nominal = ExoParams(**{k: float(p[k]) for k, _, _ in NOMINAL_KEYS},
                            armature=tuple(float(p[f"armature[{j}]"])
                                           for j in range(1, N_JOINTS + 1)))
        gait: dict[str, Any] = {}
        for f in dataclasses.fields(GaitConfig):
            v = p[f"gait.{f.name}"]
            if isinstance(GaitConfig.__dataclass_fields__[f.name].default, bool):
                v = bool(v)
            gait[f.name] = None if f.name in OPTIONAL_ZERO and v == 0.0 else v
        stab = {f.name: p[f"stabilizer.{f.name}"] for f in dataclasses.fields(StabilizerConfig)}
        stab = {k: bool(v) if isinstance(StabilizerConfig.__dataclass_fields__[k].default,
                                          bool) else v for k, v in stab.items()}
        stab = {k: None if ((k in STABILIZER_OPTIONAL_ZERO and v == 0.0)
                            or (k in STABILIZER_PRESET_DEFAULT and v < 0.0)) else v
                for k, v in stab.items()}
        overrides = {k: float(p[f"controller.{k}"]) for k in OVERRIDE_PARAMETERS
                     if float(p[f"controller.{k}"]) != 0.0}
        return cls(controller_type=str(p["controller_type"]), dt=float(p["dt"]),
                   params=nominal, gait=GaitConfig(**gait),
                   stabilizer=StabilizerConfig(**stab), overrides=overrides,
                   actuators=str(p["actuators"]))

    def to_parameters(self) -> dict[str, Any]:
        """FMU parameter values by name (all of them), the inverse of :meth:`from_parameters`."""
        out: dict[str, Any] = {"controller_type": self.controller_type, "dt": self.dt,
                               "actuators": self.actuators}
        for k, _, _ in NOMINAL_KEYS:
            out[k] = float(getattr(self.params, k))
        for j, a in enumerate(self.params.armature, start=1):
            out[f"armature[{j}]"] = float(a)
        for f in dataclasses.fields(GaitConfig):
            v = getattr(self.gait, f.name)
            out[f"gait.{f.name}"] = 0.0 if v is None else v
        for f in dataclasses.fields(StabilizerConfig):
            v = getattr(self.stabilizer, f.name)
            out[f"stabilizer.{f.name}"] = stabilizer_none(f.name) if v is None else v
        for k in OVERRIDE_PARAMETERS:
            out[f"controller.{k}"] = float(self.overrides.get(k, 0.0))
        return out

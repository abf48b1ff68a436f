"""``[plant]``: the plant FMU, how its joint variables are named, and which model it is.

The model (``exoskeleton`` or ``generic``) is the one decision of what the plant is: it
picks the controller's default tuning, the nominal model, the exoskeleton's FMU parameters
and the walking metrics. ``[plant] model`` says it; without it the plant is the exoskeleton
when no FMU is given or the FMU's ``modelIdentifier`` (read from its
``modelDescription.xml``) is ``ExoPlant``, and generic otherwise.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from fmpy import read_model_description

from confcheck import ConfigError, checks
from controller.gait.config import TERRAINS
from controller.tuning import MODELS
from plant_fmu.actuators import ACTUATOR_PRESETS
from plant_fmu.params import N_JOINTS

__all__ = ["BASES", "DEFAULT_ACTUATORS", "EXO_MODEL_IDENTIFIER", "EXO_MODEL_IDENTIFIERS", "MAX_JOINTS", "PlantSection",
           "model_of_fmu"]

BASES = ("floating", "fixed")
"""Bases of the exoskeleton (its FMU parameter ``base``)."""

EXO_MODEL_IDENTIFIER = "ExoPlant"
"""``modelIdentifier`` of the exoskeleton FMU (``plant_fmu.fmu.MODEL_NAME``, which imports
DART, hence written here; a test checks the two agree)."""

EXO_MODEL_IDENTIFIERS: tuple[str, ...] = (EXO_MODEL_IDENTIFIER, f"{EXO_MODEL_IDENTIFIER}3")
r"""``modelIdentifier``\ s of the exoskeleton FMUs: FMI 2.0 ``ExoPlant`` and FMI 3.0
``ExoPlant3`` (``plant_fmu.fmu3.MODEL_NAME``); both are the exoskeleton model and trusted."""

DEFAULT_ACTUATORS = "harmonic-drive"
"""The exoskeleton's actuator preset when ``[plant] actuators`` is not given."""
MAX_JOINTS = 1000
"""Largest ``plant.n_joints`` accepted (a guard against absurd values)."""

_PATTERNS = ("position", "velocity", "acceleration", "torque")
_EMPTY: Mapping[str, Any] = MappingProxyType({})


@lru_cache(maxsize=64)
def _model_identifier(path: str, mtime_ns: int, size: int) -> str | None:
    """``modelIdentifier`` of the FMU at ``path`` (cached per file version), or ``None``
    when it cannot be read."""
    try:
        md = read_model_description(path, validate=False)
    # fmpy raises bare exceptions for bad archives
    except Exception:  # noqa: BLE001
        return None
    kind = md.coSimulation or md.modelExchange
    return None if kind is None else str(kind.modelIdentifier)


def model_of_fmu(fmu: Path | None) -> str:
    """The model of the plant FMU ``fmu``: ``exoskeleton`` for ``None`` (the built-in
    ``ExoPlant.fmu``) or an FMU whose ``modelIdentifier`` is ``ExoPlant`` or ``ExoPlant3``
    (:data:`EXO_MODEL_IDENTIFIERS`), else ``generic``.

    An FMU that cannot be read is ``generic`` here; loading it reports why it cannot be.
    """
    if fmu is None:
        return "exoskeleton"
    try:
        st = os.stat(fmu)
    except OSError:
        return "generic"
    ident = _model_identifier(str(fmu), st.st_mtime_ns, st.st_size)
    return "exoskeleton" if ident in EXO_MODEL_IDENTIFIERS else "generic"


@dataclass(frozen=True, kw_only=True)
class PlantSection:
    """``[plant]``: the plant FMU and how joint variables are named in it.

    Parameters
    ----------
    fmu : pathlib.Path or None
        FMU file; ``None`` = the exoskeleton ``dist/ExoPlant.fmu`` (built when missing).
    model : {"exoskeleton", "generic"} or None
        What the plant is; ``None``: decided from the FMU by :func:`model_of_fmu`.
    parameters : mapping
        FMU parameters / start values by variable name (``payload_mass = 10.0`` …).
    n_joints : int
        Number of actuated joints [-] (10 for the exoskeleton).
    position, velocity, acceleration, torque : str
        Name patterns with ``{i}`` = joint 1..n (defaults ``q[{i}]``, ``dq[{i}]``,
        ``ddq[{i}]``, ``tau[{i}]``).
    base : {"floating", "fixed"}
        Exoskeleton base (FMU parameter ``base``); ignored for other FMUs.
    terrain : {"flat", "stairs", "stairs_down"}
        Exoskeleton terrain (FMU parameter ``terrain`` and ``gait.terrain``).
    actuators : {"ideal", "harmonic-drive"} or None
        Actuator and sensor preset of the exoskeleton's joints
        (:data:`plant_fmu.actuators.PRESETS`: FMU parameter values beneath ``parameters``,
        which override single values). ``ideal``: exact torque sources and sensing.
        ``None``: :data:`DEFAULT_ACTUATORS` for the exoskeleton, ``ideal`` for a generic
        plant (which has no presets).
    isolate : bool or None
        Run the FMU in a child process (:mod:`orchestrator.cosim.isolated`); ``None`` =
        isolated unless its modelIdentifier is this project's ``ExoPlant``.
    memory_limit_mb, cpu_limit_s : float
        Address-space [MiB] and CPU-time [s] limits of that child (0 = none).
    q0_perturbation : float
        Added to every joint's initial angle ``q0[i]`` [rad] (default 0). A walk is
        chaotic: rerun with ±1e-12 it shows which digits of its figures are the
        machine's rounding (another CPU or BLAS kernel changes the last bits as much).
    """

    fmu: Path | None = None
    model: str | None = None
    parameters: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    n_joints: int = N_JOINTS
    position: str = "q[{i}]"
    velocity: str = "dq[{i}]"
    acceleration: str = "ddq[{i}]"
    torque: str = "tau[{i}]"
    base: str = "floating"
    terrain: str = "flat"
    actuators: str | None = None
    isolate: bool | None = None
    memory_limit_mb: float = 4096.0
    cpu_limit_s: float = 0.0
    q0_perturbation: float = 0.0

    def __post_init__(self) -> None:
        if self.isolate is not None:
            checks.boolean("plant.isolate", self.isolate)
        for key in ("memory_limit_mb", "cpu_limit_s"):
            object.__setattr__(self, key, checks.number(f"plant.{key}", getattr(self, key),
                                                        lower=0.0))
        object.__setattr__(self, "q0_perturbation", checks.number(
            "plant.q0_perturbation", self.q0_perturbation, lower=-0.1, upper=0.1))
        if self.fmu is not None and not isinstance(self.fmu, Path):
            raise ConfigError("plant.fmu", f"must be a path, got {checks.shown(self.fmu)}")
        model = model_of_fmu(self.fmu) if self.model is None else self.model
        object.__setattr__(self, "model", checks.choice("plant.model", model, MODELS))
        n = checks.integer("plant.n_joints", self.n_joints, lower=1, upper=MAX_JOINTS)
        if self.model == "exoskeleton" and n != N_JOINTS:
            raise ConfigError("plant.n_joints", f"the exoskeleton has {N_JOINTS} joints, got "
                                                f"{n} (a plant of another model needs "
                                                "plant.model = \"generic\")")
        for key in _PATTERNS:
            pattern = checks.string(f"plant.{key}", getattr(self, key))
            if "{i}" not in pattern:
                raise ConfigError(f"plant.{key}", f"pattern {pattern!r} lacks '{{i}}'")
            try:
                pattern.format(i=1)
            except (KeyError, IndexError, ValueError, AttributeError):
                raise ConfigError(f"plant.{key}", f"pattern {pattern!r}: only '{{i}}' may "
                                                  "appear in braces") from None
        checks.choice("plant.base", self.base, BASES)
        checks.choice("plant.terrain", self.terrain, TERRAINS)
        if self.actuators is None:
            object.__setattr__(self, "actuators", DEFAULT_ACTUATORS
                               if self.model == "exoskeleton" else "ideal")
        checks.choice("plant.actuators", self.actuators, ACTUATOR_PRESETS)
        if self.actuators != "ideal" and self.model != "exoskeleton":
            raise ConfigError("plant.actuators", f"{self.actuators!r}: actuator presets are "
                                                 "the exoskeleton's (this plant is generic)")
        params = checks.table("plant.parameters", self.parameters)
        for k, v in params.items():
            if isinstance(v, (Mapping, list)) or v is None:
                raise ConfigError(f"plant.parameters.{k}",
                                  f"must be a scalar, got {checks.shown(v)}")
        object.__setattr__(self, "parameters", MappingProxyType(dict(params)))

    @classmethod
    def from_table(cls, value: Any, base_dir: Path) -> PlantSection:
        """Build from the ``[plant]`` table; a relative ``fmu`` is relative to ``base_dir``."""
        table = dict(checks.table("plant", value))
        checks.reject_unknown("plant", table, ("fmu", "model", "parameters", "n_joints",
                                               *_PATTERNS, "base", "terrain", "actuators", "isolate",
                                               "memory_limit_mb", "cpu_limit_s",
                                               "q0_perturbation"))
        if "fmu" in table:
            table["fmu"] = checks.path("plant.fmu", table["fmu"], base_dir)
        return cls(**table)

    @property
    def is_exoskeleton(self) -> bool:
        """Whether the plant is the exoskeleton (``model == "exoskeleton"``)."""
        return self.model == "exoskeleton"

    def name(self, kind: str, i: int) -> str:
        """FMU variable name of joint ``i`` (1-based) for ``kind`` (``position`` …)."""
        return getattr(self, kind).format(i=i)

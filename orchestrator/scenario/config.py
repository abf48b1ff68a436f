"""The scenario file (TOML) as frozen, keyword-only dataclasses that validate themselves.

Sections: ``[plant]``, ``[gait]`` *or* ``[reference]``, ``[controller]``, ``[master]``,
``[disturbance]``, ``[output]``, plus the sections registered by extensions
(:mod:`.extensions`). Unknown sections and keys raise
:class:`~controller.errors.ConfigError` whose message starts with the file and names the key.
Relative input paths (``plant.fmu``, ``reference.csv``) are resolved against the TOML file's
directory, ``output.dir`` against the working directory. TOML is read only here.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ..errors import ConfigError
from ..master import ALGORITHMS
from . import _checks as chk
from .extensions import extensions

__all__ = [
    "BASES",
    "SECTIONS",
    "TERRAINS",
    "ControllerSection",
    "DisturbanceSection",
    "MasterSection",
    "OutputSection",
    "PlantSection",
    "ReferenceSection",
    "Scenario",
    "load_scenario",
    "scenario_from_mapping",
]

BASES = ("floating", "fixed")
TERRAINS = ("flat", "stairs", "stairs_down")
MAX_JOINTS = 1000
"""Largest ``plant.n_joints`` accepted (a guard against absurd values)."""
_EMPTY: Mapping[str, Any] = MappingProxyType({})


@dataclass(frozen=True, kw_only=True)
class PlantSection:
    """``[plant]``: the plant FMU and how joint variables are named in it.

    Parameters
    ----------
    fmu : pathlib.Path or None
        FMU file; ``None`` = the exoskeleton ``dist/ExoPlant.fmu`` (built when missing).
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
    """

    fmu: Path | None = None
    parameters: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    n_joints: int = 10
    position: str = "q[{i}]"
    velocity: str = "dq[{i}]"
    acceleration: str = "ddq[{i}]"
    torque: str = "tau[{i}]"
    base: str = "floating"
    terrain: str = "flat"

    def __post_init__(self) -> None:
        chk.integer("plant.n_joints", self.n_joints, lower=1, upper=MAX_JOINTS)
        for key in ("position", "velocity", "acceleration", "torque"):
            pattern = chk.string(f"plant.{key}", getattr(self, key))
            if "{i}" not in pattern:
                raise ConfigError(f"plant.{key}", f"pattern {pattern!r} lacks '{{i}}'")
            try:
                pattern.format(i=1)
            except (KeyError, IndexError, ValueError, AttributeError):
                raise ConfigError(f"plant.{key}", f"pattern {pattern!r}: only '{{i}}' may "
                                                  "appear in braces") from None
        chk.choice("plant.base", self.base, BASES)
        chk.choice("plant.terrain", self.terrain, TERRAINS)
        params = chk.table("plant.parameters", self.parameters)
        for k, v in params.items():
            if isinstance(v, (Mapping, list)) or v is None:
                raise ConfigError(f"plant.parameters.{k}", f"must be a scalar, got {v!r}")
        object.__setattr__(self, "parameters", MappingProxyType(dict(params)))

    def name(self, kind: str, i: int) -> str:
        """FMU variable name of joint ``i`` (1-based) for ``kind`` (``position`` …)."""
        return getattr(self, kind).format(i=i)


@dataclass(frozen=True, kw_only=True)
class ReferenceSection:
    """``[reference]``: a joint reference from a CSV file (columns ``time``, ``q[i]``,
    optional ``dq[i]``, ``ddq[i]``; missing derivatives from a spline of the positions)."""

    csv: Path

    def __post_init__(self) -> None:
        if not isinstance(self.csv, Path):
            raise ConfigError("reference.csv", f"must be a path, got {self.csv!r}")


@dataclass(frozen=True, kw_only=True)
class ControllerSection:
    """``[controller]``: ``type`` and parameter overrides by their paper names (``Kp``,
    ``Ki``, ``Kd``, ``alpha``, ``c``, ``E``, ``eta``, ``delta``, ``tau_max`` …), each a scalar
    or a per-joint list; validated by :func:`controller.factory.make_config`."""

    type: str = "tde-ipidesmc"
    overrides: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)

    def __post_init__(self) -> None:
        from controller.factory import KINDS
        chk.choice("controller.type", self.type, KINDS)
        object.__setattr__(self, "overrides", MappingProxyType(dict(self.overrides)))


@dataclass(frozen=True, kw_only=True)
class MasterSection:
    """``[master]``: ``step`` h [s], ``stop_time`` [s] (``None`` = end of the reference),
    ``algorithm`` (``gauss-seidel`` | ``jacobi``)."""

    step: float = 1e-3
    stop_time: float | None = None
    algorithm: str = "gauss-seidel"

    def __post_init__(self) -> None:
        chk.number("master.step", self.step, lower=0.0, strict=True)
        chk.number("master.stop_time", self.stop_time, lower=0.0, strict=True,
                   allow_none=True)
        chk.choice("master.algorithm", self.algorithm, ALGORITHMS)


@dataclass(frozen=True, kw_only=True)
class DisturbanceSection:
    """``[disturbance]``: a push on the pelvis through the FMU's ``F_ext`` and measurement
    noise.

    Parameters
    ----------
    push_force : float
        Force magnitude [N] (0 = no push).
    push_direction : tuple of 3 float
        Direction in the world frame [-] (normalised here).
    push_time, push_duration : float
        Start and length of the push [s].
    noise_q, noise_ddq : float
        Standard deviations of Gaussian noise on the measured angles [rad] and
        accelerations [rad/s²] the controller sees.
    seed : int
        Seed of the noise generator.
    """

    push_force: float = 0.0
    push_direction: tuple[float, float, float] = (0.0, 1.0, 0.0)
    push_time: float = 1.0
    push_duration: float = 0.1
    noise_q: float = 0.0
    noise_ddq: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        chk.number("disturbance.push_force", self.push_force, lower=0.0)
        d = chk.vector("disturbance.push_direction", self.push_direction, 3)
        norm = math.hypot(*d)
        if norm == 0.0 or not math.isfinite(norm):
            raise ConfigError("disturbance.push_direction", "must not be the zero vector")
        object.__setattr__(self, "push_direction", tuple(x / norm for x in d))
        chk.number("disturbance.push_time", self.push_time, lower=0.0)
        chk.number("disturbance.push_duration", self.push_duration, lower=0.0)
        chk.number("disturbance.noise_q", self.noise_q, lower=0.0)
        chk.number("disturbance.noise_ddq", self.noise_ddq, lower=0.0)
        chk.integer("disturbance.seed", self.seed, lower=0)


@dataclass(frozen=True, kw_only=True)
class OutputSection:
    """``[output]``: ``dir`` (results directory), ``record`` (``comp.var`` names or glob
    patterns, plus the columns the summary needs; default every output), ``record_every``
    (every n-th tick), ``figures``,
    ``animate`` (GIF, when an extension provides it)."""

    dir: Path = Path("results")
    record: tuple[str, ...] | None = None
    record_every: int = 1
    figures: bool = True
    animate: bool = False

    def __post_init__(self) -> None:
        chk.string_list("output.record", self.record)
        chk.integer("output.record_every", self.record_every, lower=1)
        chk.boolean("output.figures", self.figures)
        chk.boolean("output.animate", self.animate)


SECTIONS = ("plant", "gait", "reference", "controller", "master", "disturbance", "output")


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A whole scenario; ``gait`` xor ``reference`` gives the joint reference.

    ``extras`` holds the parsed configs of extension sections by section name.
    ``source`` is the TOML file (``None`` for built-in defaults).
    """

    plant: PlantSection = field(default_factory=PlantSection)
    gait: Any = None  # controller.gait.GaitConfig or None
    reference: ReferenceSection | None = None
    controller: ControllerSection = field(default_factory=ControllerSection)
    master: MasterSection = field(default_factory=MasterSection)
    disturbance: DisturbanceSection = field(default_factory=DisturbanceSection)
    output: OutputSection = field(default_factory=OutputSection)
    extras: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    source: Path | None = None

    @property
    def is_exoskeleton(self) -> bool:
        """Whether the plant is our exoskeleton FMU (default FMU and 10 joints)."""
        return self.plant.fmu is None or self.plant.fmu.name == "ExoPlant.fmu"


def _path(key: str, value: Any, base: Path) -> Path:
    text = chk.string(key, value)
    try:
        p = Path(text).expanduser()
    except RuntimeError:  # "~user" without such a user
        raise ConfigError(key, f"cannot expand the home directory in {text!r}") from None
    return p if p.is_absolute() else base / p


def scenario_from_mapping(data: Mapping[str, Any], *, base_dir: Path = Path("."),
                          source: Path | None = None) -> Scenario:
    """Build and validate a :class:`Scenario` from a parsed TOML mapping.

    Parameters
    ----------
    data : mapping
        The document (sections as tables).
    base_dir : pathlib.Path
        Directory that relative paths are resolved against.
    source : pathlib.Path, optional
        File named in error messages.

    Raises
    ------
    ConfigError
        Unknown section or key, or a bad value; the message starts with the file.
    """
    try:
        return _build(data, base_dir, source)
    except ConfigError as exc:
        if source is None:
            raise
        err = ConfigError(exc.key, str(exc).split(": ", 1)[-1])
        err.args = (f"{source}: {err}",)
        err.file = source  # type: ignore[attr-defined]
        raise err from None


def _build(data: Mapping[str, Any], base: Path, source: Path | None) -> Scenario:
    from controller.factory import make_config
    from controller.gait.config import GaitConfig

    chk.table("scenario", data)
    ext = extensions(sections_only=True)
    unknown = sorted(set(data) - set(SECTIONS) - set(ext))
    if unknown:
        raise ConfigError(unknown[0], "unknown section (known: "
                                      f"{', '.join(sorted(set(SECTIONS) | set(ext)))})")
    sec = {k: chk.table(k, data.get(k, {})) for k in SECTIONS}
    if "gait" in data and "reference" in data:
        raise ConfigError("reference", "give either [gait] or [reference], not both")
    p = dict(sec["plant"])
    chk.reject_unknown("plant", p, ("fmu", "parameters", "n_joints", "position", "velocity",
                                    "acceleration", "torque", "base", "terrain"))
    if "fmu" in p:
        p["fmu"] = _path("plant.fmu", p["fmu"], base)
    plant = PlantSection(**p)
    reference = None
    gait = None
    if "reference" in data:
        r = dict(sec["reference"])
        chk.reject_unknown("reference", r, ("csv",))
        if "csv" not in r:
            raise ConfigError("reference.csv", "missing (the reference CSV file)")
        reference = ReferenceSection(csv=_path("reference.csv", r["csv"], base))
    else:
        g = dict(sec["gait"])
        if "terrain" in g and g["terrain"] != plant.terrain and "terrain" in p:
            raise ConfigError("gait.terrain", f"{g['terrain']!r} differs from plant.terrain "
                                              f"{plant.terrain!r}")
        g.setdefault("terrain", plant.terrain)
        gait = GaitConfig.from_mapping(g, where="gait")
        if gait.terrain != plant.terrain:
            plant = PlantSection(**{**p, "terrain": gait.terrain})
    c = dict(sec["controller"])
    kind = c.pop("type", "tde-ipidesmc")
    controller = ControllerSection(type=kind, overrides=c)
    m = dict(sec["master"])
    chk.reject_unknown("master", m, ("step", "stop_time", "algorithm"))
    master = MasterSection(**m)
    try:  # validates the overrides now
        make_config(controller.type, dt=master.step, n_joints=plant.n_joints,
                    overrides=controller.overrides)
    except (OverflowError, TypeError) as exc:
        raise ConfigError("controller", f"bad parameter value: {exc}") from None
    d = dict(sec["disturbance"])
    chk.reject_unknown("disturbance", d, ("push_force", "push_direction", "push_time",
                                          "push_duration", "noise_q", "noise_ddq", "seed"))
    if "push_direction" in d:
        d["push_direction"] = chk.vector("disturbance.push_direction", d["push_direction"], 3)
    disturbance = DisturbanceSection(**d)
    o = dict(sec["output"])
    chk.reject_unknown("output", o, ("dir", "record", "record_every", "figures", "animate"))
    if "dir" in o:  # relative to the working directory, not to the file
        o["dir"] = Path(chk.string("output.dir", o["dir"])).expanduser()
    if "record" in o:
        o["record"] = chk.string_list("output.record", o["record"])
    output = OutputSection(**o)
    extras = {name: e.parse(chk.table(name, data.get(name, {})), name)
              for name, e in ext.items() if e.parse is not None}
    return Scenario(plant=plant, gait=gait, reference=reference, controller=controller,
                    master=master, disturbance=disturbance, output=output,
                    extras=MappingProxyType(extras), source=source)


def load_scenario(path: str | Path | None = None,
                  overrides: Mapping[str, Mapping[str, Any]] | None = None) -> Scenario:
    """Read a scenario TOML file (or the defaults when ``path`` is None) and apply overrides.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The TOML file.
    overrides : mapping, optional
        ``{section: {key: value}}`` merged over the file (the command-line options).

    Raises
    ------
    OSError
        The file cannot be read.
    ConfigError
        Malformed TOML, unknown section or key, or a bad value (message names the file).
    """
    data: dict[str, Any] = {}
    base = Path(".")
    source = None
    if path is not None:
        source = Path(path)
        try:
            text = source.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise FileNotFoundError(f"scenario file {str(source)!r} does not exist") from None
        except UnicodeDecodeError:
            raise ConfigError("scenario", f"{source}: not a UTF-8 text file") from None
        try:
            data = tomllib.loads(text)
        except (tomllib.TOMLDecodeError, RecursionError) as exc:
            why = exc if isinstance(exc, tomllib.TOMLDecodeError) else "nested too deeply"
            err = ConfigError("scenario", f"malformed TOML: {why}")
            err.args = (f"{source}: {err}",)
            raise err from None
        base = source.parent
    overrides = dict(overrides or {})
    if "terrain" in overrides.get("plant", {}) and isinstance(data.get("gait"), Mapping):
        data["gait"] = {k: v for k, v in data["gait"].items() if k != "terrain"}
    if "gait" in overrides and "reference" in data:
        key = next(iter(overrides["gait"]), "steps")
        raise ConfigError(f"gait.{key}", f"{source}: the scenario takes its reference from "
                                         "a CSV file ([reference]), not from the planner")
    for section, values in overrides.items():
        current = data.get(section, {})
        if not isinstance(current, Mapping):
            current = {}
        data[section] = {**current, **values}
    return scenario_from_mapping(data, base_dir=base, source=source)

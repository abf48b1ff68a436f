"""The scenario file (TOML) as a frozen :class:`Scenario` of validated sections.

Sections: ``[plant]`` (:mod:`.plant_section`), ``[gait]`` (:class:`controller.gait.config.
GaitConfig`) *or* ``[reference]``, ``[controller]``, ``[master]``, ``[disturbance]``,
``[output]`` (:mod:`.sections`), plus the sections registered by extensions
(:mod:`.extensions`). Each section parses its own table; this module checks what spans
sections (the gait's terrain is the plant's, the controller overrides fit the plant and
the step). Unknown sections and keys raise :class:`confcheck.ConfigError` whose message
starts with the file and names the key. Relative input paths (``plant.fmu``,
``reference.csv``) are resolved against the TOML file's directory, ``output.dir`` against
the working directory. TOML is read only here.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from confcheck import ConfigError, checks
from controller.factory import make_config
from controller.gait.config import GaitConfig
from controller.tuning import preset_tuning
from orchestrator.exo.scenario.extensions import extensions
from orchestrator.exo.scenario.plant_section import PlantSection
from orchestrator.exo.scenario.sections import (
    ControllerSection,
    DisturbanceSection,
    MasterSection,
    OutputSection,
    ReferenceSection,
)

__all__ = ["SECTIONS", "Scenario", "load_scenario", "scenario_from_mapping"]

_EMPTY: Mapping[str, Any] = MappingProxyType({})

SECTIONS = ("plant", "gait", "reference", "controller", "master", "disturbance", "output")


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """A whole scenario; ``gait`` xor ``reference`` gives the joint reference.

    ``extras`` holds the parsed configs of extension sections by section name.
    ``source`` is the TOML file (``None`` for built-in defaults).
    """

    plant: PlantSection = field(default_factory=PlantSection)
    gait: GaitConfig | None = None
    reference: ReferenceSection | None = None
    controller: ControllerSection = field(default_factory=ControllerSection)
    master: MasterSection = field(default_factory=MasterSection)
    disturbance: DisturbanceSection = field(default_factory=DisturbanceSection)
    output: OutputSection = field(default_factory=OutputSection)
    extras: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    source: Path | None = None

    @property
    def is_exoskeleton(self) -> bool:
        """Whether the plant is the exoskeleton (``plant.model``)."""
        return self.plant.is_exoskeleton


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
        raise exc.at(source) from None


def _build(data: Mapping[str, Any], base: Path, source: Path | None) -> Scenario:
    checks.table("scenario", data)
    ext = extensions(sections_only=True)
    checks.reject_unknown("", data, (*SECTIONS, *ext), what="section")
    if "gait" in data and "reference" in data:
        raise ConfigError("reference", "give either [gait] or [reference], not both")
    plant_table = checks.table("plant", data.get("plant", {}))
    plant = PlantSection.from_table(plant_table, base)
    reference = gait = None
    if "reference" in data:
        reference = ReferenceSection.from_table(data["reference"], base)
    else:
        gait = _gait(checks.table("gait", data.get("gait", {})), plant,
                     terrain_given="terrain" in plant_table)
        if gait.terrain != plant.terrain:
            plant = dataclasses.replace(plant, terrain=gait.terrain)
    controller = ControllerSection.from_table(data.get("controller", {}), base)
    if controller.tuning is None and plant.is_exoskeleton:  # the preset's packaged gains
        packaged = preset_tuning(plant.actuators)
        if packaged is not None:
            controller = dataclasses.replace(controller, tuning=Path(packaged))
    master = MasterSection.from_table(data.get("master", {}))
    try:  # validates the overrides (and the tuning file) now
        make_config(controller.type, dt=master.step, n_joints=plant.n_joints,
                    model=plant.model, overrides=controller.overrides,
                    tuning=controller.tuning)
    except (OverflowError, TypeError) as exc:
        raise ConfigError("controller", f"bad parameter value: {exc}") from None
    except OSError as exc:
        raise ConfigError("controller.tuning", f"cannot read the tuning file "
                                               f"{str(controller.tuning)!r}: "
                                               f"{exc.strerror or exc}") from None
    disturbance = DisturbanceSection.from_table(data.get("disturbance", {}))
    output = OutputSection.from_table(data.get("output", {}))
    extras = {name: e.parse(checks.table(name, data.get(name, {})), name)
              for name, e in ext.items() if e.parse is not None}
    return Scenario(plant=plant, gait=gait, reference=reference, controller=controller,
                    master=master, disturbance=disturbance, output=output,
                    extras=MappingProxyType(extras), source=source)


def _gait(table: Mapping[str, Any], plant: PlantSection, *, terrain_given: bool) -> GaitConfig:
    """The ``[gait]`` section on the plant's terrain (a different one given in both is an
    error)."""
    g = dict(table)
    if "terrain" in g and g["terrain"] != plant.terrain and terrain_given:
        raise ConfigError("gait.terrain", f"{checks.shown(g['terrain'])} differs from "
                                          f"plant.terrain {plant.terrain!r}")
    g.setdefault("terrain", plant.terrain)
    return GaitConfig.from_mapping(g, where="gait")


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
        data = checks.read_toml(source, "scenario", "scenario file")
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

"""The scenario sections besides ``[plant]`` and ``[gait]``, each a frozen dataclass that
validates itself and parses its own TOML table (``from_table``).

``[reference]`` (a CSV joint reference), ``[controller]``, ``[master]``, ``[disturbance]``
and ``[output]``; each raises :class:`confcheck.ConfigError` naming the dotted key.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

from confcheck import ConfigError, checks
from controller.factory import KINDS
from controller.tuning import COMMON
from orchestrator.cosim.master import ALGORITHMS
from orchestrator.cosim.recording import RESULT_FORMATS

COMMON_TUNING = COMMON
"""``[controller] tuning`` value (and ``--tuning`` argument) for the common procedure alone
(the packaged file without its per-law gain tables)."""

__all__ = ["COMMON_TUNING", "ControllerSection", "DisturbanceSection", "MasterSection", "OutputSection",
           "ReferenceSection"]

_EMPTY: Mapping[str, Any] = MappingProxyType({})


@dataclass(frozen=True, kw_only=True)
class ReferenceSection:
    """``[reference]``: a joint reference from a CSV file (columns ``time``, ``q[i]``,
    optional ``dq[i]``, ``ddq[i]``; missing derivatives from a spline of the positions)."""

    csv: Path

    def __post_init__(self) -> None:
        if not isinstance(self.csv, Path):
            raise ConfigError("reference.csv", f"must be a path, got {checks.shown(self.csv)}")

    @classmethod
    def from_table(cls, value: Any, base_dir: Path) -> ReferenceSection:
        """Build from the ``[reference]`` table; a relative ``csv`` is relative to
        ``base_dir``."""
        table = checks.table("reference", value)
        checks.reject_unknown("reference", table, ("csv",))
        if "csv" not in table:
            raise ConfigError("reference.csv", "missing (the reference CSV file)")
        return cls(csv=checks.path("reference.csv", table["csv"], base_dir))


@dataclass(frozen=True, kw_only=True)
class ControllerSection:
    """``[controller]``: ``type`` and parameter overrides by their paper names (``Kp``,
    ``Ki``, ``Kd``, ``alpha``, ``c``, ``E``, ``eta``, ``delta``, ``tau_max`` …), each a scalar
    or a per-joint list; validated by :func:`controller.factory.make_config` once the plant
    and the step are known. ``tuning``: a tuning file (format of ``controller/tuning.toml``,
    e.g. the ``tuned.toml`` of ``exocosim tune``; relative to the scenario file), ``None``
    (not given) = the packaged defaults, or ``"common"`` = the common procedure alone (the
    packaged file without its per-law gain tables)."""

    type: str = "tde-ipidesmc"
    overrides: Mapping[str, Any] = field(default_factory=lambda: _EMPTY)
    tuning: Path | str | None = None

    def __post_init__(self) -> None:
        checks.choice("controller.type", self.type, KINDS)
        object.__setattr__(self, "overrides", MappingProxyType(dict(self.overrides)))

    @classmethod
    def from_table(cls, value: Any, base_dir: Path) -> ControllerSection:
        """Build from the ``[controller]`` table (``type``, ``tuning`` + overrides); a
        relative ``tuning`` file is relative to ``base_dir``."""
        table = dict(checks.table("controller", value))
        kind = table.pop("type", cls.type)
        tuning = table.pop("tuning", None)
        if tuning is not None and tuning != COMMON_TUNING:
            tuning = checks.path("controller.tuning", tuning, base_dir)
        return cls(type=kind, overrides=table, tuning=tuning)


@dataclass(frozen=True, kw_only=True)
class MasterSection:
    """``[master]``: ``step`` h [s], ``stop_time`` [s] (``None`` = end of the reference),
    ``algorithm`` (``gauss-seidel`` | ``jacobi``), ``step_timeout`` [s] (longest FMI call
    of an isolated FMU before its process is killed; 0 = none), ``event_detection``
    (end the plant's step at a contact flag's rise: :mod:`orchestrator.cosim.events`)."""

    step: float = 1e-3
    stop_time: float | None = None
    algorithm: str = "gauss-seidel"
    step_timeout: float = 60.0
    event_detection: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "step", checks.number("master.step", self.step, lower=0.0,
                                                       strict=True))
        object.__setattr__(self, "stop_time", checks.number(
            "master.stop_time", self.stop_time, lower=0.0, strict=True, allow_none=True))
        checks.choice("master.algorithm", self.algorithm, ALGORITHMS)
        object.__setattr__(self, "step_timeout", checks.number(
            "master.step_timeout", self.step_timeout, lower=0.0))
        object.__setattr__(self, "event_detection", checks.boolean(
            "master.event_detection", self.event_detection))

    @classmethod
    def from_table(cls, value: Any) -> MasterSection:
        """Build from the ``[master]`` table."""
        return checks.from_table(cls, value, "master")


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
        for key in ("push_force", "push_time", "push_duration", "noise_q", "noise_ddq"):
            object.__setattr__(self, key, checks.number(f"disturbance.{key}",
                                                        getattr(self, key), lower=0.0))
        d = checks.vector("disturbance.push_direction", self.push_direction, 3)
        norm = math.hypot(*d)
        if norm == 0.0 or not math.isfinite(norm):
            raise ConfigError("disturbance.push_direction", "must not be the zero vector")
        object.__setattr__(self, "push_direction", tuple(x / norm for x in d))
        object.__setattr__(self, "seed", checks.integer("disturbance.seed", self.seed,
                                                        lower=0))

    @classmethod
    def from_table(cls, value: Any) -> DisturbanceSection:
        """Build from the ``[disturbance]`` table."""
        return checks.from_table(cls, value, "disturbance")


@dataclass(frozen=True, kw_only=True)
class OutputSection:
    """``[output]``: ``dir`` (results directory), ``record`` (``comp.var`` names or glob
    patterns, plus the columns the summary needs; default every output), ``record_every``
    (every n-th tick), ``figures``, ``animate`` (GIF, when an extension provides it),
    ``format`` (``"csv"``: ``results.csv``; ``"parquet"``: ``results.parquet``, with
    pyarrow)."""

    dir: Path = Path("results")
    record: tuple[str, ...] | None = None
    record_every: int = 1
    figures: bool = True
    animate: bool = False
    format: str = "csv"

    def __post_init__(self) -> None:
        if not isinstance(self.dir, Path):
            raise ConfigError("output.dir", f"must be a path, got {checks.shown(self.dir)}")
        object.__setattr__(self, "record", checks.string_list("output.record", self.record,
                                                              allow_none=True))
        object.__setattr__(self, "record_every", checks.integer(
            "output.record_every", self.record_every, lower=1))
        checks.boolean("output.figures", self.figures)
        checks.boolean("output.animate", self.animate)
        checks.choice("output.format", self.format, RESULT_FORMATS)

    @classmethod
    def from_table(cls, value: Any) -> OutputSection:
        """Build from the ``[output]`` table; a relative ``dir`` is relative to the working
        directory, not to the scenario file."""
        table = dict(checks.table("output", value))
        checks.reject_unknown("output", table, ("dir", "record", "record_every", "figures",
                                                "animate", "format"))
        if "dir" in table:
            table["dir"] = checks.path("output.dir", table["dir"])
        return cls(**table)

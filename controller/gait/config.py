"""Gait planner configuration (paper §3 symbols), a frozen keyword-only dataclass.

Conventions (see also :mod:`controller.gait.planner`)
-----------------------------------------------------
- ``D_s`` is the **step length**: the x distance between two successive footprints (left,
  right, left …) and the hip's advance per half period ``T_c``. A swing foot in steady gait
  travels ``2 D_s`` (Huang et al. 2001's convention; the paper's Eq. (9) writes the swing as
  ``kD_s → (k+1)D_s``, i.e. the paper's ``D_s`` is our ``2 D_s``).
- ``x_sd`` / ``x_ed`` are the hip's x ahead of the **rear** (about to swing) foot's ankle at
  the start / end of double support (Eq. 12); ``y_sd`` / ``y_ed`` the lateral hip offsets of
  Eq. (13) toward the stance foot at the end of double support / at the swing apex.
- Times are measured from the start of a step (= the start of its double support).
"""

from __future__ import annotations

import dataclasses
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from confcheck import ConfigError, checks
from plant_fmu.params import STAIR_START

__all__ = ["DEFAULTS_FILE", "MAX_COUNT", "TERRAINS", "GaitConfig", "load_gait_config",
           "terrain_overrides"]

TERRAINS: tuple[str, ...] = ("flat", "stairs", "stairs_down")
"""Terrains the planner knows."""

MAX_COUNT = 1000
"""Largest accepted ``steps`` / ``stair_count``."""


DEFAULTS_FILE = Path(__file__).with_name("default_gait.toml")
"""The data file with the per-terrain overrides."""


@lru_cache(maxsize=1)
def _tables() -> dict[str, Any]:
    return tomllib.loads(DEFAULTS_FILE.read_text(encoding="utf-8"))


def terrain_overrides(terrain: str) -> dict[str, Any]:
    """Keys that ``terrain`` changes from the dataclass defaults (empty for flat ground)."""
    table = _tables().get(terrain, {})
    return dict(table) if isinstance(table, dict) else {}


_COUNTS = {"steps": 0, "stair_count": 1}
"""Whole-number keys and their smallest value (the largest is :data:`MAX_COUNT`)."""
_OPTIONAL = ("T_o", "L")
_POSITIVE = ("T_c", "T_d", "H", "z_h", "stair_rise", "stair_run", "stair_H", "T_start",
             "T_stop", "dt", "dt_opt")
_NON_NEGATIVE = ("D_s", "t_rest", "y_sd", "y_ed", "y_start", "y_stop", "y_sd_start",
                 "y_sd_stop", "stair_hip_lead", "stair_heel_off")
_AT_MOST_ONE = ("stair_hip_lead", "stair_heel_off")  # [-], [rad]


@dataclass(frozen=True, kw_only=True)
class GaitConfig:
    """All parameters of the ZMP gait planner (validated on construction).

    Parameters
    ----------
    T_c : float
        Half walking period, duration of one step [s].
    T_d : float
        Double-support duration inside a step [s] (``0 < T_d < T_c``).
    T_o : float or None
        Time of the swing apex after the step's start [s] (``T_d < T_o < T_c``);
        ``None`` → mid-swing ``(T_c + T_d)/2``.
    D_s : float
        Step length (footprint to footprint) [m].
    L : float or None
        Swing-ankle x at the apex, measured from the lift-off position [m], for a full
        ``2 D_s`` swing (scaled for half steps); ``None`` → ``D_s`` (mid-way).
    H : float
        Swing-ankle height at the apex above the higher of the lift-off and landing
        ground [m] (must exceed the ankle height ``l_fh``).
    z_h : float
        Hip height above the ground under the feet [m] (constant on flat ground).
    scale_to_body : bool
        ``True``: ``z_h`` is the hip height for the default wearer (``ExoParams()``); the
        planner scales its part above the ankle, ``z_h - l_fh``, by the nominal model's
        shank + thigh length over the default's (same knee bend for every wearer).
    x_sd, x_ed : float
        Hip x ahead of the rear ankle at the start / end of double support [m] (Eq. 12).
    y_sd, y_ed : float
        Lateral hip offset toward the stance foot at the end of double support / at the
        swing apex [m] (Eq. 13).
    x_start : float
        Hip x ahead of the feet at the end of the start gait's weight shift [m].
    x_stop : float
        Hip x ahead of the final footprints when the last swing lands [m].
    y_start : float
        Lateral hip shift toward the first swing foot during the start gait's weight shift
        (anticipatory, at lift-off − T_d) [m].
    y_stop : float
        Lateral hip offset past the midline, away from the last stance foot, at the last
        touchdown + T_d [m].
    y_sd_start, y_sd_stop : float
        Lateral hip offset toward the stance foot at the start gait's lift-off / at the
        last touchdown [m] (``y_sd`` at every other step's lift-off and start).
    steps : int
        Full walking steps between the start half step and the closing half step (flat
        terrain; on stairs the footprints follow the stairs).
    terrain : str
        ``"flat"``, ``"stairs"`` (up) or ``"stairs_down"`` (the same treads going down).
    stair_count : int
        Number of stairs (risers).
    stair_rise, stair_run : float
        Riser height and tread depth [m].
    stair_start : float
        x of the first riser (front edge of the first stair) [m].
    stair_H : float
        Sole clearance above the highest tread under the swing foot at the stair swing's
        two inner via-points [m].
    stair_hip_lead : float
        Where the hip height sits at mid double support on stairs, between the rear
        foot's ground (0) and the stance foot's (1) [-].
    stair_foot_pitch : float
        Toe-down pitch of the swing foot at the first z via-point of a stair swing [rad]
        (the spline peaks at about 1.5 times it; 0: flat swing foot).
    stair_heel_off : float
        Toe-down pitch [rad] reached at lift-off by a foot that swings down a stair: in the
        double support before the swing it pivots about its toe edge (heel-off, the
        paper's toe-off ``q_s`` of Eq. 9), so the trailing ankle need not dorsiflex past
        its limit while the body lowers onto the front leg; it is level again at
        ``CLIMB_PITCH_END`` of the swing (0: the foot stays flat until it lifts).
    t_rest : float
        Quiet standing before the start and after the stop [s].
    T_start : float
        Duration of the start gait's weight-shift double support [s].
    T_stop : float
        Duration of the final double support into standing [s].
    dt : float
        Sample period of the plan [s].
    dt_opt : float
        Sample period used for the cost J inside the optimiser [s].
    """

    T_c: float = 0.8  # [s]
    T_d: float = 0.16  # [s]
    T_o: float | None = None  # [s]
    D_s: float = 0.30  # [m]
    L: float | None = None  # [m]
    H: float = 0.118  # [m] ankle apex (5 cm sole clearance over l_fh = 0.068 m)
    z_h: float = 0.83  # [m]
    x_sd: float = 0.1237  # [m]
    x_ed: float = 0.2000  # [m]
    y_sd: float = 0.0213  # [m]
    y_ed: float = 0.0522  # [m]
    x_start: float = 0.0063  # [m]
    x_stop: float = 0.0112  # [m]
    y_start: float = 0.0003  # [m]
    y_stop: float = 0.0001  # [m]
    y_sd_start: float = 0.0272  # [m]
    y_sd_stop: float = 0.0274  # [m]
    steps: int = 10
    terrain: str = "flat"
    stair_count: int = 4
    stair_rise: float = 0.10  # [m]
    stair_run: float = 0.30  # [m]
    stair_start: float = STAIR_START  # [m]
    stair_H: float = 0.05  # [m]
    stair_hip_lead: float = 0.5  # [-]
    stair_foot_pitch: float = 0.0  # [rad]
    stair_heel_off: float = 0.0  # [rad]
    t_rest: float = 0.5  # [s]
    T_start: float = 0.8  # [s]
    T_stop: float = 0.8  # [s]
    dt: float = 0.001  # [s]
    dt_opt: float = 0.01  # [s]
    scale_to_body: bool = True

    def __post_init__(self) -> None:
        where = "gait"
        for f in dataclasses.fields(self):
            key, value = f"{where}.{f.name}", getattr(self, f.name)
            if f.name == "terrain":
                checks.choice(key, value, TERRAINS)
            elif f.name == "scale_to_body":
                checks.boolean(key, value)
            elif f.name in _COUNTS:
                object.__setattr__(self, f.name, checks.integer(
                    key, value, lower=_COUNTS[f.name], upper=MAX_COUNT))
            else:
                lower = 0.0 if f.name in _POSITIVE or f.name in _NON_NEGATIVE else None
                upper = 1.0 if f.name in _AT_MOST_ONE else None
                object.__setattr__(self, f.name, checks.number(
                    key, value, lower=lower, upper=upper,
                    strict=f.name in _POSITIVE, allow_none=f.name in _OPTIONAL))
        if self.D_s == 0.0 and self.terrain != "flat":
            raise ConfigError(f"{where}.D_s", "must be > 0 on stairs (0 = stepping in place "
                                              "is for flat ground), got 0.0")
        if self.T_d >= self.T_c:
            raise ConfigError(f"{where}.T_d", f"must be < T_c = {self.T_c} s, got {self.T_d}")
        if self.T_o is not None and not self.T_d < self.T_o < self.T_c:
            raise ConfigError(f"{where}.T_o",
                              f"must lie in (T_d, T_c) = ({self.T_d}, {self.T_c}) s, "
                              f"got {self.T_o}")
        if self.L is not None and not 0.0 < self.L < 2.0 * self.D_s:
            raise ConfigError(f"{where}.L", f"must lie in (0, 2 D_s) = (0, {2 * self.D_s}) m, "
                              f"got {self.L}")
        if self.dt > self.T_d / 4.0:
            raise ConfigError(f"{where}.dt", f"must be <= T_d/4 = {self.T_d / 4} s, got {self.dt}")
        if self.dt_opt > self.T_d / 2.0:
            raise ConfigError(f"{where}.dt_opt",
                              f"must be <= T_d/2 = {self.T_d / 2} s, got {self.dt_opt}")

    # ------------------------------------------------------------------ derived
    @property
    def T_apex(self) -> float:
        """Swing apex time after the step's start [s] (``T_o`` or mid-swing)."""
        return self.T_o if self.T_o is not None else 0.5 * (self.T_c + self.T_d)

    @property
    def L_apex(self) -> float:
        """Swing apex x from lift-off for a full ``2 D_s`` swing [m] (``L`` or ``D_s``)."""
        return self.L if self.L is not None else self.D_s

    def replace(self, **changes: Any) -> GaitConfig:
        """Return a validated copy with ``changes`` applied."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any], where: str = "gait") -> GaitConfig:
        """Build a config from a mapping (e.g. a TOML table), validating every key.

        Keys not given take the terrain's defaults: the dataclass defaults on flat ground,
        plus the terrain's table of ``default_gait.toml`` (``[stairs]``, ``[stairs_down]``)
        (so ``{"terrain": "stairs"}`` is the default stair plan; ``GaitConfig(terrain=
        "stairs")`` alone is not).

        Raises
        ------
        ConfigError
            For an unknown key, a value of the wrong type or out of range; the error's
            ``key`` is dotted (``gait.T_d``).
        """
        checks.reject_unknown(where, checks.table(where, mapping),
                              [f.name for f in dataclasses.fields(cls)])
        merged = dict(mapping)
        terrain = merged.get("terrain", "flat")
        if isinstance(terrain, str) and terrain in TERRAINS:
            merged = {**terrain_overrides(terrain), **merged}
        try:
            return cls(**merged)
        except ConfigError as exc:
            if where != "gait" and exc.key.startswith("gait."):
                raise exc.under(where, replace="gait") from None
            raise


def load_gait_config(path: str | Path, table: str = "gait") -> GaitConfig:
    """Read a TOML file's ``[gait]`` table (or the whole file if it has none).

    Raises
    ------
    OSError
        If the file cannot be read.
    ConfigError
        For bad TOML or bad values; the message names the file and the dotted key.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(table, f"not valid TOML: {exc}", source=path) from None
    except RecursionError:
        raise ConfigError(table, "not valid TOML: nested too deeply", source=path) from None
    mapping = data.get(table, data) if isinstance(data.get(table), dict) else data
    try:
        return GaitConfig.from_mapping(mapping, where=table)
    except ConfigError as exc:
        raise exc.at(path) from None

"""Default gait configurations per terrain.

Flat ground uses :class:`GaitConfig`'s own defaults (human-scale, tuned once with
:func:`controller.gait.optimize.optimize_gait` on the start/stop offsets as well). Stairs
use the ``[stairs]`` table of ``controller/gait/default_gait.toml`` on top of them: a
slower gait (``T_c`` 1.2 s) and its own tuned hip offsets.
"""

from __future__ import annotations

import tomllib
from functools import lru_cache
from pathlib import Path
from typing import Any

from controller.errors import ConfigError
from controller.gait.config import TERRAINS, GaitConfig

__all__ = ["DEFAULTS_FILE", "default_config", "terrain_overrides"]

DEFAULTS_FILE = Path(__file__).with_name("default_gait.toml")
"""The data file with the per-terrain overrides."""


@lru_cache(maxsize=1)
def _tables() -> dict[str, Any]:
    return tomllib.loads(DEFAULTS_FILE.read_text(encoding="utf-8"))


def terrain_overrides(terrain: str) -> dict[str, Any]:
    """Keys that ``terrain`` changes from the dataclass defaults (empty for flat ground)."""
    table = _tables().get(terrain, {})
    return dict(table) if isinstance(table, dict) else {}


def default_config(terrain: str = "flat", **overrides: Any) -> GaitConfig:
    """The default plan's configuration for ``terrain`` (``"flat"``, ``"stairs"``,
    ``"stairs_down"``).

    ``overrides`` are applied last (validated like any key, e.g. ``steps=4``).
    """
    if terrain not in TERRAINS:
        raise ConfigError("gait.terrain", f"must be one of {', '.join(TERRAINS)}, "
                          f"got {terrain!r}")
    return GaitConfig.from_mapping({**overrides, "terrain": terrain})

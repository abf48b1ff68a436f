"""Default gait configurations per terrain.

Flat ground uses :class:`GaitConfig`'s own defaults (human-scale, tuned with
:func:`controller.gait.optimize.optimize_gait` on the start/stop offsets as well). Other
terrains add their table of ``controller/gait/default_gait.toml`` (read by
:mod:`controller.gait.config`, which owns that file) on top of them.
"""

from __future__ import annotations

from typing import Any

from confcheck.checks import choice
from controller.gait.config import DEFAULTS_FILE, TERRAINS, GaitConfig, terrain_overrides

__all__ = ["DEFAULTS_FILE", "default_config", "terrain_overrides"]

def default_config(terrain: str = "flat", **overrides: Any) -> GaitConfig:
    """The default plan's configuration for ``terrain`` (``"flat"``, ``"stairs"``,
    ``"stairs_down"``).

    ``overrides`` are applied last (validated like any key, e.g. ``steps=4``).
    """
    choice("gait.terrain", terrain, TERRAINS)
    return GaitConfig.from_mapping({**overrides, "terrain": terrain})

"""Terrain geometry of the DART world: stairs going down (``terrain = "stairs_down"``)."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.config import GaitConfig
from controller.gait.footsteps import terrain_height
from plant_fmu.plant import ExoPlant


def _box_tops(plant: ExoPlant, x: float) -> float:
    """Highest top face of the terrain's DART boxes that cover world ``x`` [m]."""
    best = -np.inf
    skel = plant.model.terrain_skeleton
    for b in range(skel.getNumBodyNodes()):
        body = skel.getBodyNode(b)
        for s in range(body.getNumShapeNodes()):
            node = body.getShapeNode(s)
            size = np.asarray(node.getShape().getSize())
            c = np.asarray(node.getWorldTransform().translation())
            if abs(x - c[0]) < 0.5 * size[0]:
                best = max(best, float(c[2] + 0.5 * size[2]))
    return best


@pytest.mark.parametrize("rise", [0.10, 0.15])
def test_stairs_down_boxes_match_the_planners_terrain(rise):
    """Stairs down: the DART boxes' top faces are 0 on the platform before stair_start and
    -i*rise on tread i (the last one continuing as the ground), the same heights the plant's
    fall check and the gait planner use."""
    plant = ExoPlant(terrain="stairs_down", stair_count=4, stair_rise=rise, stair_run=0.30,
                     stair_start=0.80)
    gait = GaitConfig.from_mapping({"terrain": "stairs_down", "stair_rise": rise})
    for x, want in ((0.0, 0.0), (0.79, 0.0), (0.95, -rise), (1.25, -2 * rise),
                    (1.55, -3 * rise), (1.85, -4 * rise), (3.0, -4 * rise)):
        assert _box_tops(plant, x) == pytest.approx(want, abs=1e-9)
        assert plant.model.terrain.height_at(x) == pytest.approx(want, abs=1e-9)
        assert float(terrain_height(gait, np.array(x))) == pytest.approx(want, abs=1e-9)

"""The replay poses the plant's own bodies: fed a plant's recorded outputs, it puts every
shape-carrying body where the plant's DART world had it."""

from __future__ import annotations

import numpy as np
import pytest

from plant_fmu.fmu_variables import parameter_values
from plant_fmu.plant import ExoPlant
from plant_fmu.replay import replay, rpy_matrix


def _walk(plant: ExoPlant, n: int) -> tuple[list, list]:
    """Outputs and body transforms of ``n`` 10 ms steps with a small torque pattern."""
    outs, poses = [], []
    for k in range(n):
        plant.set_torques(20.0 * np.sin(0.3 * k + np.arange(10)))
        plant.advance(0.01)
        outs.append(plant.outputs())
        poses.append({name: b.getWorldTransform().matrix()
                      for name, b in plant.model.bodies.items()})
    return outs, poses


@pytest.mark.parametrize("base, terrain", [("floating", "flat"), ("fixed", "flat"),
                                           ("floating", "stairs")])
def test_replayed_bodies_are_the_plants_bodies(base, terrain):
    """Every shape-carrying body's world pose from the replay of pelvis_pos, pelvis_rpy and
    q equals the plant's own DART pose to 1e-12 m (rotation to 1e-12), for both bases."""
    plant = ExoPlant(base=base, terrain=terrain)
    outs, poses = _walk(plant, 15)
    rp = replay(parameter_values({"base": base, "terrain": terrain}),
                [o.pelvis_pos for o in outs], [o.pelvis_rpy for o in outs],
                [o.q for o in outs])
    assert rp.bodies == ("pelvis", "right_thigh", "right_shank", "right_foot", "left_thigh",
                         "left_shank", "left_foot")
    for k, pose in enumerate(poses):
        for j, name in enumerate(rp.bodies):
            assert np.max(np.abs(rp.poses[k, j] - pose[name])) < 1e-12, (k, name)


def test_terrain_boxes_are_the_plants_terrain():
    """The replay's terrain is the ground plus one box per stair (4 by default), each the
    size the plant's terrain skeleton has."""
    rp = replay({"terrain": "stairs"}, np.zeros((1, 3)), np.zeros((1, 3)), np.zeros((1, 10)))
    assert len(rp.terrain) == 5
    assert np.allclose(rp.terrain[1].size, [0.30, 3.0, 0.10])


def test_rpy_matrix_is_z_y_x():
    """rpy_matrix(r, p, y) = Rz(y) Ry(p) Rx(r), checked on single-axis rotations."""
    a = 0.3
    c, s = np.cos(a), np.sin(a)
    assert np.allclose(rpy_matrix([a, 0, 0]), [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert np.allclose(rpy_matrix([0, a, 0]), [[c, 0, s], [0, 1, 0], [-s, 0, c]])
    assert np.allclose(rpy_matrix([0, 0, a]), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    r = rpy_matrix([0.1, 0.2, 0.3])
    assert np.allclose(r, rpy_matrix([0, 0, 0.3]) @ rpy_matrix([0, 0.2, 0])
                       @ rpy_matrix([0.1, 0, 0]), atol=1e-15)

"""Physics of the plain plant class: standing statics, falling, stairs, pushes, fixed base."""

import numpy as np
import pytest

from plant_fmu.plant import ExoPlant

from .helpers import hold


@pytest.fixture(scope="module")
def standing_run():
    """5 s of standing at 1 ms under a joint PD, sampled every 10 ms."""
    plant = ExoPlant()
    q0 = np.array(plant.params.q0)
    samples = hold(plant, q0, 5.0, every=10)
    return plant, samples


def test_standing_stays_up(standing_run):
    """Held by a joint PD for 5 s the floating base neither falls nor sinks (< 5 mm)."""
    _, samples = standing_run
    z0 = samples[0][1][32]
    for t, y, flags in samples:
        assert not flags[2], f"fallen at t = {t}"
        assert flags[0] and flags[1], f"a foot lost contact at t = {t}"
        assert abs(y[32] - z0) < 5e-3


def test_standing_vertical_force_is_weight(standing_run):
    """After 0.5 s, Σ vertical contact force = total mass × g within 1 % at every sample."""
    plant, samples = standing_run
    weight = plant.total_mass * plant.gravity
    for t, y, _ in samples:
        if t > 0.5:
            assert y[42] + y[43] == pytest.approx(weight, rel=0.01), f"t = {t}"
    # and the two feet share the load of a symmetric stance equally
    assert samples[-1][1][42] == pytest.approx(samples[-1][1][43], rel=0.02)


def test_standing_cop_is_com_projection(standing_run):
    """At the end of 5 s standing still, the measured CoP/ZMP equals the CoM projection
    within 1 mm."""
    plant, _ = standing_run
    o = plant.outputs()
    np.testing.assert_allclose(o.zmp, o.com[:2], atol=1e-3)
    # the overall CoP is the force-weighted mean of the per-foot CoPs
    mean = (o.F_z_right * o.cop_right + o.F_z_left * o.cop_left) / (o.F_z_right + o.F_z_left)
    np.testing.assert_allclose(o.zmp, mean, atol=1e-9)


def test_reset_puts_feet_flat_on_the_ground():
    """After reset, both soles are level and 0 m above the ground, ankle midpoint at (x, y)."""
    plant = ExoPlant()
    plant.reset(position=(0.3, -0.2))
    o = plant.outputs()
    p = plant.params
    np.testing.assert_allclose([o.ankle_right[2], o.ankle_left[2]], [p.l_fh, p.l_fh],
                               atol=1e-12)
    np.testing.assert_allclose(o.foot_rpy_right, 0.0, atol=1e-12)
    np.testing.assert_allclose(o.foot_rpy_left, 0.0, atol=1e-12)
    np.testing.assert_allclose((o.ankle_right[:2] + o.ankle_left[:2]) / 2, [0.3, -0.2],
                               atol=1e-12)
    np.testing.assert_allclose(o.q, p.q0, atol=0)
    assert o.ankle_left[1] - o.ankle_right[1] == pytest.approx(p.l_1, abs=1e-12)


def test_zero_torque_falls():
    """With zero joint torques the wearer collapses within 3 s and `fallen` becomes true."""
    plant = ExoPlant()
    for _ in range(300):
        plant.advance(1e-2)
        if plant.output_flags()[2]:
            break
    assert plant.output_flags()[2]
    assert plant.time < 3.0
    assert plant.outputs().pelvis_pos[2] < 0.8


def test_stairs_standing_touches_only_that_stair():
    """Placed on stair 2 and held for 0.5 s, every contact is with stair 2 and carries m g."""
    plant = ExoPlant(terrain="stairs", stair_count=3, stair_rise=0.12, stair_run=0.35,
                     stair_start=0.5)
    plant.reset(position=(0.5 + 1.5 * 0.35 - 0.05, 0.0))
    o = plant.outputs()
    assert o.ankle_right[2] == pytest.approx(2 * 0.12 + plant.params.l_fh, abs=1e-12)
    hold(plant, np.array(plant.params.q0), 0.5)
    contacts = plant.model.world.getLastCollisionResult().getContacts()
    assert len(contacts) >= 4
    touched = set()
    for c in contacts:
        for obj in (c.collisionObject1, c.collisionObject2):
            touched.add(obj.getShapeFrame().getName().split("_ShapeNode")[0])
    assert touched == {"stair_2", "right_foot", "left_foot"}
    o = plant.outputs()
    assert o.F_z_right + o.F_z_left == pytest.approx(plant.total_mass * plant.gravity,
                                                     rel=0.01)
    assert not o.fallen


def test_push_force_adds_to_the_ground_reaction():
    """A constant 150 N downward push on the pelvis raises Σ F_z by 150 N (statics, 1 %)."""
    plant = ExoPlant()
    q0 = np.array(plant.params.q0)
    hold(plant, q0, 0.5)
    plant.set_external_force([0.0, 0.0, -150.0])
    hold(plant, q0, 1.0)
    o = plant.outputs()
    weight = plant.total_mass * plant.gravity
    assert o.F_z_right + o.F_z_left == pytest.approx(weight + 150.0, rel=0.01)


def test_fixed_base_hangs_free():
    """With the fixed base the pelvis stays put, the feet never touch and F_z is zero."""
    plant = ExoPlant(base="fixed")
    p0 = plant.outputs().pelvis_pos
    samples = hold(plant, np.array(plant.params.q0), 0.5, every=50)
    for _, y, flags in samples:
        np.testing.assert_array_equal(y[30:33], p0)
        assert y[42] == 0.0 and y[43] == 0.0
        assert not flags.any()

"""Capture-point step adjustment: the rule against the LIPM, the kinematic clamps, the
configuration, and the stabiliser stepping towards a measured DCM error."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from confcheck import ConfigError
from controller.gait.planner import plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import Stabilizer, time_to_touchdown
from controller.stabilizer.stepping import capture_offset, clamp_footstep
from plant_fmu.params import ExoParams

OMEGA = math.sqrt(9.81 / 0.8)
"""LIPM natural frequency of a 0.8 m CoM height [1/s]."""


def test_capture_point_of_a_known_state_is_x_plus_xdot_over_omega():
    """With no CoP room, no dead band and no time left, the offset is the LIPM capture
    point x + ẋ/ω of the state (x = 0.03 m, ẋ = 0.35 m/s, ω = sqrt(9.81/0.8))."""
    x, xd = 0.03, 0.35
    expected = 0.03 + 0.35 / 3.5017852589786222  # sqrt(9.81 / 0.8) by hand
    assert capture_offset(x + xd / OMEGA, 0.0, 0.0, 0.0, OMEGA, 0.0, 1.0) == \
        pytest.approx(expected, rel=1e-12)


def test_offset_is_the_dcm_error_left_at_touchdown_by_a_cop_on_the_sole_edge():
    """A LIPM (c̈ = ω² (c - p)) whose CoP stays on the sole edge b = 0.05 m for T = 0.25 s
    from ξ0 = 0.12 m ends with ξ(T) - b equal to the offset (integrated numerically)."""
    b, T, xi0 = 0.05, 0.25, 0.12
    c0, cd0 = 0.04, (0.12 - 0.04) * OMEGA

    def f(_t: float, s: np.ndarray) -> list[float]:
        return [s[1], OMEGA ** 2 * (s[0] - b)]

    sol = solve_ivp(f, (0.0, T), [c0, cd0], rtol=1e-11, atol=1e-13)
    xi_T = sol.y[0, -1] + sol.y[1, -1] / OMEGA
    assert capture_offset(xi0, -b, b, 0.0, OMEGA, T, 1.0) == pytest.approx(xi_T - b, rel=1e-8)


@pytest.mark.parametrize(("e", "lo", "hi", "dead", "t", "gain", "expected"), [
    (0.04, -0.05, 0.05, 0.0, 0.3, 1.0, 0.0),                           # inside the room
    (0.055, -0.05, 0.05, 0.01, 0.3, 1.0, 0.0),                          # inside the dead band
    (0.08, -0.05, 0.05, 0.01, 0.2, 1.0, 0.02 * math.exp(OMEGA * 0.2)),  # beyond it
    (-0.08, -0.05, 0.05, 0.0, 0.1, 2.0, -0.06 * math.exp(OMEGA * 0.1)),  # the other side, k=2
    (0.08, 0.02, 0.05, 0.0, -1.0, 1.0, 0.03),                           # no time left
    (-0.01, 0.02, 0.05, 0.0, 0.0, 1.0, -0.01),                          # lo > 0 counts as 0
])
def test_offset_steps_over_only_the_excess(e, lo, hi, dead, t, gain, expected):
    """The offset is gain · (e beyond the room plus dead band) · exp(ω max(t, 0)), 0 inside."""
    assert capture_offset(e, lo, hi, dead, OMEGA, t, gain) == pytest.approx(expected,
                                                                            abs=1e-15)


@pytest.mark.parametrize(("dx", "dy", "side", "expected"), [
    (0.3, 0.22, 1, (0.3, 0.22)),     # a nominal left step is left alone
    (0.7, 0.20, 1, (0.5, 0.20)),     # too long
    (-0.6, 0.60, 1, (-0.5, 0.45)),   # too far back and too wide
    (0.3, 0.05, 1, (0.3, 0.15)),     # too narrow
    (0.3, -0.10, 1, (0.3, 0.15)),    # the left foot would cross to the right: no crossing
    (0.3, 0.10, 0, (0.3, -0.15)),    # the right foot would cross to the left
    (0.3, -0.30, 0, (0.3, -0.30)),   # a wide right step inside the limits
])
def test_clamp_keeps_the_step_reachable_and_uncrossed(dx, dy, side, expected):
    """|dx| ≤ 0.5 m and 0.15 m ≤ lateral distance ≤ 0.45 m on the swing foot's own side."""
    assert clamp_footstep(dx, dy, side, 0.5, 0.15, 0.45) == pytest.approx(expected)


@pytest.mark.parametrize(("table", "key"), [
    ({"step_adjust": True, "reanchor": False}, "stabilizer.step_adjust"),
    ({"step_min_width": 0.5, "step_max_width": 0.4}, "stabilizer.step_min_width"),
    ({"step_speed": 0.0}, "stabilizer.step_speed"),
    ({"step_gain": -1.0}, "stabilizer.step_gain"),
])
def test_bad_step_settings_name_their_key(table, key):
    """Step adjustment without re-anchoring, crossed width limits and out-of-range values
    raise ConfigError naming the key."""
    with pytest.raises(ConfigError) as err:
        StabilizerConfig.from_mapping(table)
    assert err.value.key == key


def test_time_to_touchdown_counts_down_each_single_support():
    """0.3 s of single support on a 0.1 s grid counts 0.3, 0.2, 0.1 and is 0 elsewhere."""
    t = np.arange(8) * 0.1
    phase = np.array([0, 0, 1, 1, 1, 0, 2, 2])
    np.testing.assert_allclose(time_to_touchdown(t, phase),
                               [0, 0, 0.3, 0.2, 0.1, 0, 0.1, 0.0], atol=1e-12)


@pytest.fixture(scope="module")
def walk():
    params = ExoParams()
    plan = plan_gait(None, params)
    return params, walking_reference(plan, params, StabilizerConfig())


def _drive(params, ref, cfg, roll_rate):
    """Step a stabiliser from 4.35 s (double support: the CoM-rate filter settles) through
    the single support around 4.82 s on the reference's own joint angles, with the measured
    pelvis roll drifting by ``roll_rate`` [rad/s] from 4.75 s (the whole body tipping
    sideways about the stance foot), planned loads on the feet; returns the stabiliser
    after 4.90 s."""
    st = Stabilizer(ref, params, cfg, 1e-3)
    plan = ref.plan
    weight = 850.0  # [N]
    k0, k1 = int(np.searchsorted(ref.t, 4.35)), int(np.searchsorted(ref.t, 4.90))
    for k in range(k0, k1 + 1):
        rpy = np.array([roll_rate * max(ref.t[k] - 4.75, 0.0), 0.0, 0.0])
        flags = plan.stance_flags[k]
        F = weight * flags / max(int(flags.sum()), 1)
        cop = (plan.ankle_right[k, :2], plan.ankle_left[k, :2])
        st.step(k, ref.q[k], rpy, (float(F[0]), float(F[1])), cop)
    return st


def test_unperturbed_reference_does_not_step(walk):
    """On its own reference the stabiliser with step adjustment on adjusts nothing and aims
    the swing foot at its planned footprint (re-anchoring shifts are zero here)."""
    params, ref = walk
    st = _drive(params, ref, StabilizerConfig(step_adjust=True), 0.0)
    assert np.all(st.adjust == 0.0)
    k = int(np.searchsorted(ref.t, 4.90))
    np.testing.assert_allclose(st.aim[1], ref.plan.ankle_left[k, :2], atol=1e-9)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_a_body_tipping_sideways_moves_the_swing_foot_the_same_way(walk, sign):
    """The body tipping sideways in right stance (a lateral DCM error, either way) moves
    the left swing footprint the way the CoM goes, more for a faster tip, by at most
    max_step_adjust, and towards the right no closer than step_min_width to the stance
    ankle (no crossing); nothing moves with step adjustment off."""
    params, ref = walk
    on = StabilizerConfig(step_adjust=True)
    slow = _drive(params, ref, on, 0.5 * sign)
    fast = _drive(params, ref, on, 1.0 * sign)
    off = _drive(params, ref, StabilizerConfig(), 1.0 * sign)
    k = int(np.searchsorted(ref.t, 4.90))
    moved = np.sign(fast.com[1] - ref.com[k, 1])
    assert np.all(off.adjust == 0.0)
    assert 0.0 < moved * slow.adjust[1, 1] < moved * fast.adjust[1, 1] <= 0.25 + 1e-12
    width = fast.aim[1, 1] - ref.plan.ankle_right[k, 1]
    assert 0.15 - 1e-12 <= width <= 0.45 + 1e-12

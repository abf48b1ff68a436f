"""Splines and Cartesian trajectories: via-points, clamped ends, C¹/C² at every knot, delay."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait.config import GaitConfig
from controller.gait.footsteps import build_timeline
from controller.gait.splines import (
    ankle_via_points_rigid,
    ankle_via_points_toe_heel,
    clamped_cubic,
    rest_to_rest,
)
from controller.gait.trajectories import (
    ankle_trajectory,
    hip_knots,
    hip_trajectory,
    swing_knots,
)
from plant_fmu.params import ExoParams

P = ExoParams()
CFG = GaitConfig(steps=6)
TL = build_timeline(CFG, P)
KNOTS = hip_knots(CFG, TL, CFG.x_sd, CFG.x_ed, CFG.y_sd, CFG.y_ed)
EPS = 1e-7  # [s] one-sided offset at a knot


def test_clamped_cubic_meets_via_points_and_end_velocities():
    """A clamped cubic through Eq. (9)-(10) knots meets every via-point and both end slopes."""
    t, x, z = ankle_via_points_toe_heel(2, T_c=0.8, T_d=0.16, T_o=0.48, D_s=0.6, L=0.3,
                                        H=0.12, l_ff=0.17, l_fb=0.07, l_fh=0.068,
                                        q_s=0.3, q_e=0.2)
    for y in (x, z):
        s = clamped_cubic(t, y, 0.0, 0.0)
        assert np.allclose(s(t), y, atol=1e-14)
        assert abs(s(t[0], 1)) < 1e-12 and abs(s(t[-1], 1)) < 1e-12
    s = clamped_cubic([0.0, 1.0, 2.0], [0.0, 1.0, 0.0], 0.5, -2.0)
    assert s(0.0, 1) == pytest.approx(0.5) and s(2.0, 1) == pytest.approx(-2.0)


def test_toe_heel_via_points_reduce_to_rigid_for_zero_angles():
    """Eq. (9)-(10) with q_s = q_e = 0 give the rigid-sole knots of Eq. (19)."""
    kw = {"T_c": 0.8, "T_d": 0.16, "T_o": 0.48, "D_s": 0.6, "L": 0.3, "H": 0.12, "l_fh": 0.068}
    a = ankle_via_points_toe_heel(3, l_ff=0.17, l_fb=0.07, q_s=0.0, q_e=0.0, **kw)
    b = ankle_via_points_rigid(3, **kw)
    for u, v in zip(a, b):
        assert np.allclose(u, v, atol=1e-15)


def test_rest_to_rest_meets_points_with_zero_end_velocity_and_acceleration():
    """The quintic rest-to-rest spline interpolates and starts/ends with zero vel and acc."""
    t = np.array([0.0, 0.3, 0.5, 1.1])
    y = np.array([0.0, 0.2, 0.25, 0.6])
    s = rest_to_rest(t, y)
    assert np.allclose(s(t), y, atol=1e-13)
    for nu in (1, 2):
        assert abs(s(t[0], nu)) < 1e-10 and abs(s(t[-1], nu)) < 1e-10


def _jumps(f, knots, nu):
    knots = np.asarray(knots)
    return np.abs(f(knots + EPS, nu) - f(knots - EPS, nu)).max()


def test_ankles_are_c2_at_every_knot():
    """Ankle position, velocity and acceleration are continuous at every swing knot and at
    lift-off / touchdown (the joins with the resting foot)."""
    for side in ("left", "right"):
        knots = []
        for s in TL.swings:
            if s.side == side:
                tx, _, tz, _ = swing_knots(CFG, P, s)
                knots += list(tx) + list(tz)
        f = lambda t, nu, side=side: ankle_trajectory(CFG, P, TL, side, t, nu)
        for nu, tol in ((0, 1e-6), (1, 1e-5), (2, 1e-3)):
            assert _jumps(f, knots, nu) < tol, (side, nu)


def test_hip_is_c2_at_every_knot_and_meets_its_via_points():
    """Hip x, y, z are C² at every via-point (Eq. 12-14) and pass through them."""
    f = lambda t, nu: hip_trajectory(KNOTS, t, nu)
    all_knots = np.concatenate([KNOTS.t_x, KNOTS.t_y])
    for nu, tol in ((0, 1e-6), (1, 1e-5), (2, 1e-3)):
        assert _jumps(f, all_knots, nu) < tol
    assert np.allclose(hip_trajectory(KNOTS, KNOTS.t_x)[:, 0], KNOTS.x, atol=1e-12)
    assert np.allclose(hip_trajectory(KNOTS, KNOTS.t_y)[:, 1], KNOTS.y, atol=1e-12)


def test_hip_velocity_equal_at_successive_step_starts():
    """Eq. (14): in steady gait ẋ_h and |ẏ_h| are equal at kT_c and (k+1)T_c within 2 mm/s
    (the one global spline's start/stop effects decay step by step), 0.3 mm/s mid-gait."""
    starts = np.array([s.t_start for s in TL.swings[2:-2]])
    v = hip_trajectory(KNOTS, starts, 1)
    assert np.ptp(v[:, 0]) < 2e-3
    assert np.ptp(np.abs(v[:, 1])) < 2e-3
    assert abs(v[-1, 0] - v[-2, 0]) < 3e-4


def test_right_leg_is_left_delayed_by_Tc():
    """In steady gait the right ankle is the left one delayed by T_c, shifted by D_s in x and
    mirrored to y = −l_1/2."""
    t0, t1 = TL.swings[1].t_start, TL.swings[-3].t_land
    t = np.linspace(t0, t1, 2000)
    left = ankle_trajectory(CFG, P, TL, "left", t)
    right = ankle_trajectory(CFG, P, TL, "right", t + CFG.T_c)
    assert np.allclose(right[:, 0], left[:, 0] + CFG.D_s, atol=1e-12)
    assert np.allclose(right[:, 1], -left[:, 1])
    assert np.allclose(right[:, 2], left[:, 2], atol=1e-12)


def test_swing_via_points_follow_eq19():
    """A steady flat swing passes x_from, x_from + L, x_to and l_fh, H, l_fh at its knot
    times kT_c+T_d, kT_c+T_o, (k+1)T_c (Eq. 19 with our D_s = half the swing)."""
    s = TL.swings[3]
    t = np.array([s.t_lift, s.t_start + CFG.T_apex, s.t_land])
    a = ankle_trajectory(CFG, P, TL, s.side, t)
    assert np.allclose(a[:, 0], [s.x_from, s.x_from + CFG.L_apex, s.x_from + 2 * CFG.D_s])
    assert np.allclose(a[:, 2], [P.l_fh, CFG.H, P.l_fh])


def test_stair_foot_pitch_is_c2_and_zero_on_the_ground():
    """The stair swing-foot pitch is 0 whenever the foot is down, passes stair_foot_pitch at
    its via-point, and has no jump in value, rate or acceleration at its knots."""
    from controller.gait import default_config
    from controller.gait.trajectories import CLIMB_TAU_Z, foot_pitch

    cfg = default_config("stairs")
    tl = build_timeline(cfg, P)
    t = np.arange(0.0, tl.t_end, 1e-3)
    for side in ("left", "right"):
        phi = foot_pitch(cfg, tl, side, t)
        down = ankle_trajectory(cfg, P, tl, side, t, 1)[:, 2] == 0.0
        down &= np.all(ankle_trajectory(cfg, P, tl, side, t, 1) == 0.0, axis=1)
        assert np.all(phi[down] == 0.0)
        climbs = [sw for sw in tl.swings if sw.side == side and sw.g_to != sw.g_from]
        t_via = np.array([sw.t_lift + CLIMB_TAU_Z[0] * (sw.t_land - sw.t_lift) for sw in climbs])
        assert np.allclose(foot_pitch(cfg, tl, side, t_via), cfg.stair_foot_pitch)
        d2 = np.diff(phi, 2) / 1e-6  # second difference ≈ acceleration [rad/s²]
        assert np.abs(np.diff(d2)).max() < 0.5  # no acceleration step between samples

"""Default plans (flat and stairs): ZMP inside the support polygon, joint limits, consistency."""

from __future__ import annotations

import numpy as np
import pytest

from controller.gait import default_config, plan_gait
from controller.gait.footsteps import sole_clearance
from controller.gait.kinematics import foot_pitches, leg_ik
from controller.gait.planner import double_support_margin
from plant_fmu.kinematics import body_frames_from_right_foot
from plant_fmu.params import ExoParams

P = ExoParams()


def _rx(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(b: float) -> np.ndarray:
    c, s = np.cos(b), np.sin(b)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


@pytest.fixture(scope="module")
def flat():
    return plan_gait(default_config("flat"))


@pytest.fixture(scope="module")
def stairs():
    return plan_gait(default_config("stairs"))


@pytest.mark.parametrize("name", ["flat", "stairs"])
def test_default_plan_zmp_inside_support_and_both_feet_loaded_in_double_support(name,
                                                                              request):
    """The default plan's multi-mass ZMP is ≥ 1 cm inside the support polygon at every sample
    (measured 1.97 cm flat, 1.43 cm stairs) and in double support ≥ 2 cm inside the band
    between the feet (2.25 / 3.55 cm), so no stance foot is planned to carry nothing. Before
    the start and stop had their own lateral offsets (``y_sd_start``, ``y_sd_stop``) and the
    optimiser its double-support penalty, the flat start gait put the ZMP 0.34 cm beyond the
    left foot's centre line (polygon margin 1.60 cm)."""
    plan = request.getfixturevalue(name)
    assert plan.zmp_in_support_fraction == 1.0
    assert plan.min_zmp_margin >= 0.01
    assert plan.min_ds_margin >= 0.02


def test_double_support_margin_is_the_zmp_distance_inside_the_band():
    """Feet at y = ±0.11 m: in double support the margin is the ZMP's distance from the
    nearer foot's centre line (0.11 m at the midline, 0.01 m at y = 0.10 m, −0.02 m at
    y = −0.13 m, beyond the right foot); in single support it is +inf."""
    y = np.array([0.0, 0.10, -0.13, 0.10])
    flags = np.array([[True, True], [True, True], [True, True], [True, False]])
    d = double_support_margin(y, np.full(4, -0.11), np.full(4, 0.11), flags)
    assert d[:3] == pytest.approx([0.11, 0.01, -0.02], abs=1e-15)
    assert d[3] == np.inf


def test_default_flat_plan_has_start_10_steps_and_stop(flat):
    """The default flat plan: start half step, 10 full steps, closing half step, 1 kHz grid."""
    assert flat.n_steps == 12
    assert np.array_equal(flat.t, np.arange(flat.t.shape[0]) * 0.001)
    xs = [f.x for f in flat.footsteps]
    assert xs[:3] == [0.0, 0.0, pytest.approx(0.30)]
    assert xs[-1] == xs[-2] == pytest.approx(11 * 0.30)


@pytest.mark.parametrize("name", ["flat", "stairs"])
def test_joint_angles_inside_model_limits(name, request):
    """All 10 joint angles of the default plan stay inside ExoParams' q_min / q_max (on
    stairs thanks to the toe-down swing-foot pitch)."""
    plan = request.getfixturevalue(name)
    assert np.all(plan.q >= np.array(P.q_min)) and np.all(plan.q <= np.array(P.q_max))


def test_flat_plan_feet_stay_flat(flat):
    """On flat ground (stair_foot_pitch = 0) Eq. (2) holds: both feet stay flat."""
    assert np.abs(np.array(foot_pitches(flat.q))).max() < 1e-12


@pytest.mark.parametrize("name", ["flat", "stairs"])
def test_knees_stay_bent(name, request):
    """Knees stay bent by more than 0.3 rad over the whole gait (straight is IK-singular)."""
    plan = request.getfixturevalue(name)
    assert plan.q[:, 2].max() < -0.3 and plan.q[:, 7].min() > 0.3


@pytest.mark.parametrize("name", ["flat", "stairs"])
def test_q_reproduces_planned_ankles_through_dh_chain(name, request):
    """FK of the planned q (Table 1 chain from the right ankle) puts the left ankle and the
    hips where the plan says, and the pelvis level."""
    plan = request.getfixturevalue(name)
    k = np.arange(0, plan.t.shape[0], 97)
    T = body_frames_from_right_foot(P, plan.q[k])
    # the right foot's own rotation (toe-down pitch φ_r in its leg's plane, 0 when flat)
    psi, phi = plan.q[k, 0], foot_pitches(plan.q[k])[0]
    R0 = np.array([_rx(a) @ _ry(b) @ _rx(-a) for a, b in zip(psi, phi)])
    pos = np.einsum("kij,knj->kni", R0, T[:, :, :3, 3]) + plan.ankle_right[k][:, None, :]
    assert np.allclose(pos[:, 9], plan.ankle_left[k], atol=1e-10)
    assert np.allclose(0.5 * (pos[:, 4] + pos[:, 7]), plan.hip[k], atol=1e-10)
    assert np.allclose(R0 @ T[:, 5, :3, :3], np.eye(3), atol=1e-10)


def test_dq_ddq_are_derivatives_of_q(flat):
    """dq and ddq agree with finite differences of the sampled q and dq."""
    dt = flat.config.dt
    dq_fd = np.gradient(flat.q, dt, axis=0)
    ddq_fd = np.gradient(flat.dq, dt, axis=0)
    assert np.max(np.abs(dq_fd[1:-1] - flat.dq[1:-1])) < 2e-3 * max(1.0, np.abs(flat.dq).max())
    assert np.max(np.abs(ddq_fd[1:-1] - flat.ddq[1:-1])) < 0.05 * np.abs(flat.ddq).max()


def test_starts_and_ends_standing(flat):
    """The plan starts and ends at rest, hip over the middle of the feet, both feet down."""
    for k in (0, -1):
        assert np.allclose(flat.dq[k], 0.0, atol=1e-9)
        assert flat.phase[k] == 0 and flat.stance_flags[k].all()
        mid = 0.5 * (flat.ankle_right[k] + flat.ankle_left[k])
        assert np.allclose(flat.hip[k, :2], mid[:2], atol=1e-12)


def test_phases_match_feet(flat):
    """A foot off the ground (stance flag False) is exactly the swing foot of phase 1 / 2,
    and a foot flagged on the ground rests at the ankle height."""
    assert np.array_equal(~flat.stance_flags[:, 1], flat.phase == 1)
    assert np.array_equal(~flat.stance_flags[:, 0], flat.phase == 2)
    on_r = flat.stance_flags[:, 0]
    assert np.allclose(flat.ankle_right[on_r, 2], P.l_fh)


@pytest.mark.parametrize("terrain, rise", [("stairs", 0.10), ("stairs_down", 0.10),
                                           ("stairs_down", 0.15), ("stairs_down", 0.18)])
def test_stairs_soles_never_enter_the_stairs_and_clear_the_edges(stairs, terrain, rise):
    """On stairs (up, and down with the rear foot's heel-off) no sole point is ever below
    the terrain (to 20 µm), and a sole (pitched toe-down in a stair swing) passing over a
    stair edge clears the edge's upper tread by at least 1.5 cm."""
    if terrain != "stairs":
        stairs = plan_gait(default_config(terrain, stair_rise=rise))
    cfg = stairs.config
    u = np.linspace(-P.l_fb, P.l_ff, 60)[None, :]
    edges = cfg.stair_start + cfg.stair_run * np.arange(cfg.stair_count)
    heights = (cfg.stair_rise * np.arange(1, cfg.stair_count + 1) if terrain == "stairs"
               else -cfg.stair_rise * np.arange(cfg.stair_count))  # the edge's upper tread
    for a, phi in zip((stairs.ankle_right, stairs.ankle_left), foot_pitches(stairs.q)):
        assert sole_clearance(cfg, P, a, pitch=phi).min() > -2e-5  # quintic undershoot ~9 µm
        c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
        xs = a[:, 0, None] + c * u - s * P.l_fh
        zs = a[:, 2, None] - s * u - c * P.l_fh
        for x_e, h in zip(edges, heights):
            over = (xs[:, 0] < x_e) & (xs[:, -1] > x_e)
            resting = np.isclose(zs[:, 0], h, atol=1e-6) & np.isclose(zs[:, -1], h, atol=1e-6)
            k = np.flatnonzero(over & ~resting)
            z_at_edge = np.array([np.interp(x_e, xs[i], zs[i]) for i in k])
            assert (z_at_edge - h).min() >= 0.015, (x_e, (z_at_edge - h).min())


def test_stairs_footprints_on_treads(stairs):
    """Each stair footprint's sole lies on one tread, at the tread's height."""
    cfg = stairs.config
    for f in stairs.footsteps:
        i = np.floor((f.x - cfg.stair_start) / cfg.stair_run) + 1
        heel, toe = f.x - P.l_fb, f.x + P.l_ff
        if i >= 1:
            lo = cfg.stair_start + (i - 1) * cfg.stair_run
            assert lo <= heel and toe <= lo + cfg.stair_run
            assert f.z == pytest.approx(min(i, cfg.stair_count) * cfg.stair_rise + P.l_fh)
        else:
            assert toe < cfg.stair_start and f.z == pytest.approx(P.l_fh)


def test_ik_matches_plan_q(flat):
    """Re-running the leg IK on the plan's Cartesian trajectories reproduces q."""
    half = np.array([0.0, 0.5 * P.l_1, 0.0])
    q = leg_ik(P, flat.hip - half, flat.hip + half, flat.ankle_right, flat.ankle_left)
    assert np.allclose(q, flat.q, atol=1e-12)


@pytest.mark.parametrize("steps", [0, 1, 3])
def test_any_number_of_steps_keeps_the_margin(steps):
    """Short plans (0, 1, 3 full steps) also keep the ZMP ≥ 1 cm inside the support polygon
    and ≥ 2 cm inside the feet's band in double support, and have steps + 2 swings."""
    plan = plan_gait(default_config("flat", steps=steps, dt=0.002))
    assert plan.n_steps == steps + 2
    assert plan.min_zmp_margin >= 0.01
    assert plan.min_ds_margin >= 0.02


@pytest.mark.parametrize("name", ["flat", "stairs"])
def test_foot_pitch_attribute_matches_q(name, request):
    """plan.foot_pitch equals the pitches encoded in q (foot_pitches), 0 on flat ground."""
    plan = request.getfixturevalue(name)
    assert np.allclose(plan.foot_pitch, np.stack(foot_pitches(plan.q), axis=-1), atol=1e-12)
    if name == "flat":
        assert np.all(plan.foot_pitch == 0.0)


@pytest.fixture(scope="module")
def stairs_down():
    return plan_gait(default_config("stairs_down"))


def _toe_edge(a: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """(x, z) of the sole's toe edge for ankle positions ``a`` (N, 3) and toe-down pitch
    ``phi`` (N,) [m] (rigid sole: l_ff ahead of and l_fh below the ankle)."""
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([a[:, 0] + c * P.l_ff - s * P.l_fh, a[:, 2] - s * P.l_ff - c * P.l_fh], 1)


def test_heel_off_rolls_the_rear_foot_about_its_fixed_toe_edge(stairs_down):
    """Going down, in every double support before a swing down a stair the rear foot pitches
    from 0 to stair_heel_off at lift-off while its toe edge stays where it rests (to 1e-9 m);
    the pitch the IK gives the leg (foot_pitches(q)) is the planned one (1e-9 rad)."""
    from controller.gait.footsteps import build_timeline

    plan = stairs_down
    cfg = plan.config
    assert cfg.stair_heel_off == 0.3
    phis = foot_pitches(plan.q)
    down = [s for s in build_timeline(cfg, P).swings if s.g_to < s.g_from]
    assert len(down) == cfg.stair_count + 1  # three treads, the first step down, the closing
    for s in down:
        f = 0 if s.side == "right" else 1
        a = plan.ankle_right if f == 0 else plan.ankle_left
        ds = (plan.t >= s.t_start) & (plan.t <= s.t_lift)
        phi = plan.foot_pitch[ds, f]
        assert phi[0] == pytest.approx(0.0, abs=1e-6)  # the first sample at or after t_start
        assert phi[-1] == pytest.approx(cfg.stair_heel_off, abs=1e-6)
        assert np.all(np.diff(phi) >= -1e-12)
        toe = _toe_edge(a[ds], phi)
        assert np.abs(toe - [s.x_from + P.l_ff, s.g_from]).max() < 1e-9
        assert np.abs(phis[f][ds] - phi).max() < 1e-9


def test_heel_off_ankle_rates_are_the_derivatives_of_its_path(stairs_down):
    """The analytic ankle velocity and acceleration of the heel-off pivot and of the swing
    that follows equal central differences of the ankle path (h = 1e-5 s)."""
    from controller.gait.footsteps import build_timeline
    from controller.gait.trajectories import ankle_trajectory

    cfg = stairs_down.config
    tl = build_timeline(cfg, P)
    s = next(s for s in tl.swings if s.g_to < s.g_from and s.index > 2)
    t = np.linspace(s.t_start + 1e-3, s.t_lift + 0.2, 101)
    h = 1e-5
    pos = [ankle_trajectory(cfg, P, tl, s.side, t + d) for d in (-h, 0.0, h)]
    v = ankle_trajectory(cfg, P, tl, s.side, t, nu=1)
    acc = ankle_trajectory(cfg, P, tl, s.side, t, nu=2)
    assert np.abs(v - (pos[2] - pos[0]) / (2 * h)).max() < 1e-6
    assert np.abs(acc - (pos[2] - 2 * pos[1] + pos[0]) / h**2).max() < 1e-2 * np.abs(acc).max()


@pytest.mark.parametrize("rise", [0.10, 0.15, 0.18])
def test_heel_off_brings_the_descent_plan_toward_the_joint_limits(rise):
    """Going down, the flat rear foot (stair_heel_off = 0) makes the plan ask the ankle
    pitches for 0.41 / 0.55 / 0.65 rad beyond their stops (rises 0.10 / 0.15 / 0.18 m) and
    the knees for up to 0.24 rad; with the default heel-off the worst excess falls to
    0.13 / 0.26 / 0.36 rad (measured), the knees keep at least 0.08 rad. Not yet inside
    every limit: the closing step and the rear ankle early in double support still ask
    too much (what stairs down still misses)."""
    lo, hi = np.array(P.q_min), np.array(P.q_max)

    def excess(plan):
        return np.maximum(plan.q - hi, lo - plan.q).max(axis=0)  # per joint, > 0 beyond

    flat = excess(plan_gait(default_config("stairs_down", stair_rise=rise, stair_heel_off=0.0)))
    heel = excess(plan_gait(default_config("stairs_down", stair_rise=rise)))
    measured = {0.10: (0.41, 0.13), 0.15: (0.55, 0.26), 0.18: (0.65, 0.36)}[rise]
    assert flat.max() == pytest.approx(measured[0], abs=0.02)
    assert heel.max() == pytest.approx(measured[1], abs=0.02)
    assert max(heel[2], heel[7]) <= -0.075


@pytest.mark.parametrize("wearer", [(50.0, 1.55, 0.834), (45.0, 1.45, None)])
def test_a_short_wearers_trailing_swing_foot_pitches_to_keep_the_ankle_off_its_stop(wearer):
    """A short wearer's feet trail the hip in the closing half step: held level, the
    lifted right foot bent the 50 kg x 1.55 m wearer's ankle to 0.834 rad (measured),
    0.034 rad past its 0.8 rad stop. The planner pitches such a swing foot toe-down instead:
    every joint keeps SWING_ANKLE_MARGIN from its ExoParams limits, the ankle angle is the
    level-foot IK's minus the pitch (q2 - φ_r, q9 + φ_l, re-solved here), the pitch is
    toe-down and only while the foot is in the air (flat at lift-off and touchdown), the
    sole stays above the floor, and dq, ddq stay the derivatives of q."""
    from controller.gait.planner import SWING_ANKLE_MARGIN

    body_mass, body_height, level_peak = wearer
    p = ExoParams(body_mass=body_mass, body_height=body_height)
    plan = plan_gait(default_config("flat"), p)
    lo, hi = np.array(p.q_min), np.array(p.q_max)
    assert np.minimum(plan.q - lo, hi - plan.q).min() >= SWING_ANKLE_MARGIN - 1e-9
    half = np.array([0.0, 0.5 * p.l_1, 0.0])
    level = leg_ik(p, plan.hip - half, plan.hip + half, plan.ankle_right, plan.ankle_left)
    phi_r, phi_l = plan.foot_pitch[:, 0], plan.foot_pitch[:, 1]
    assert np.allclose(plan.q[:, 1], level[:, 1] - phi_r, atol=1e-9)
    assert np.allclose(plan.q[:, 8], level[:, 8] + phi_l, atol=1e-9)
    if level_peak is not None:
        assert level[:, 1].max() == pytest.approx(level_peak, abs=0.002)
    assert phi_r.max() > 0.02  # the guard acted
    assert plan.foot_pitch.min() >= -1e-3  # toe-down (a spline's undershoot aside)
    assert np.all(plan.foot_pitch[plan.stance_flags] == 0.0)
    for k, ankle in enumerate((plan.ankle_right, plan.ankle_left)):
        assert sole_clearance(plan.config, p, ankle, pitch=plan.foot_pitch[:, k]).min() > -1e-12
    dt = plan.config.dt
    ddq_fd = np.gradient(plan.dq, dt, axis=0)
    assert np.max(np.abs(np.gradient(plan.q, dt, axis=0) - plan.dq)[1:-1]) < \
        2e-3 * max(1.0, np.abs(plan.dq).max())
    assert np.max(np.abs(ddq_fd - plan.ddq)[1:-1]) < 0.05 * np.abs(plan.ddq).max()

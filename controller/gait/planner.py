"""The gait planner: ``plan_gait(config, params) -> GaitPlan`` (paper §3).

Public API (stable; consumed by the walking co-simulation)
----------------------------------------------------------
``plan_gait(config=GaitConfig(), params=ExoParams()) -> GaitPlan``. All arrays are sampled
at ``t_k = k·config.dt`` from 0 to the end of the final standing:

=================  =========  ==========================================================
attribute          shape      meaning [unit]
=================  =========  ==========================================================
``t``              (N,)       sample times [s]
``q, dq, ddq``     (N, 10)    joint angles [rad], rates [rad/s], accelerations [rad/s²],
                              Table 1 numbering (column ``i-1`` = joint ``i``), D-H signs
``ankle_right``    (N, 3)     right ankle joint centre, world [m] (``ankle_left`` same)
``hip``            (N, 3)     pelvis origin = midpoint of the hip joints, world [m]
``com, dcom``      (N, 3)     whole-body CoM [m] and its velocity [m/s]
``zmp``            (N, 2)     planned multi-mass ZMP, Eq. (7)-(8) [m]
``margin``         (N,)       signed ZMP distance to the support polygon's edge [m]
``ds_margin``      (N,)       in double support, the ZMP's lateral distance inside the band
                              between the feet's centre lines [m] (+inf in single
                              support; :func:`double_support_margin`)
``foot_pitch``     (N, 2)     toe-down pitch of the right / left foot in its leg's plane
                              [rad] (0 on the ground's level parts, except a swing foot
                              trailing the hip, :func:`trailing_pitch`; pass to
                              ``leg_ik`` as ``pitch_right`` / ``pitch_left`` when
                              re-solving the IK)
``phase``          (N,)       0 double support / standing, 1 right stance (left swing),
                              2 left stance (right swing)
``stance_flags``   (N, 2)     bool, foot on the ground: column 0 right, 1 left
``polygon_index``  (N,)       index into ``polygons`` (``support_polygon(k)``)
=================  =========  ==========================================================

``polygons`` is a tuple of (M, 2) counter-clockwise vertex arrays [m]; ``footsteps`` a
tuple of :class:`Footstep` (both initial footprints, then one per swing, in order);
``n_steps`` the number of swings (start half step + ``steps`` + closing half step on flat
ground); ``J, J_s, J_d`` the cost of Eq. (17)-(18) over the walking samples [m²].

dq and ddq are central differences (step ``H_DIFF`` = 0.1 ms) of the closed-form IK
evaluated on the analytic splines, not of the sampled q (error < 1e-5 rad/s² away from
knots); the hip and ankle derivatives are the splines' own.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from confcheck import ConfigError
from controller.gait.config import GaitConfig
from controller.gait.footsteps import Timeline, build_timeline, sole_clearance
from controller.gait.kinematics import leg_ik, segment_coms, segment_masses
from controller.gait.splines import rest_to_rest
from controller.gait.trajectories import (
    HipKnots,
    ankle_trajectory,
    foot_pitch,
    hip_knots,
    hip_trajectory,
)
from controller.gait.zmp import (
    GRAVITY,
    cost_J,
    cost_weights,
    foot_rectangle,
    multimass_zmp,
    polygon_edges,
    signed_margin_edges,
    support_polygon,
)
from plant_fmu.params import ExoParams

__all__ = [
    "H_DIFF",
    "KNEE_STATIC_SHARE",
    "STAIR_MAX_STRETCH",
    "SWING_ANKLE_MARGIN",
    "TRAILING_PITCH_MAX",
    "Footstep",
    "GaitPlan",
    "Support",
    "body_scaled",
    "double_support_margin",
    "max_stretch",
    "plan_gait",
    "sample_times",
    "static_knee_torque",
    "support_of",
    "trailing_pitch",
    "with_trailing_pitch",
]

H_DIFF = 1e-4
"""Time step of the central differences for dq, ddq and the segment accelerations [s]."""


@dataclass(frozen=True)
class Footstep:
    """A footprint: ``side`` ("left"/"right"), ankle ``x, y, z`` [m], ``yaw`` [rad], and the
    time ``t`` [s] from which the foot rests there (0 for the initial footprints)."""

    side: str
    x: float
    y: float
    z: float
    yaw: float
    t: float


@dataclass(frozen=True)
class Support:
    """Per-sample support data: phase, stance flags, polygon index, J centre [m]."""

    phase: NDArray[np.int64]
    stance_flags: NDArray[np.bool_]
    polygon_index: NDArray[np.int64]
    polygons: tuple[NDArray[np.float64], ...]
    centre: NDArray[np.float64]
    walking: NDArray[np.bool_]


@dataclass(frozen=True, eq=False)
class GaitPlan:
    """A sampled gait reference (see the module docstring for every attribute)."""

    config: GaitConfig
    t: NDArray[np.float64]
    q: NDArray[np.float64]
    dq: NDArray[np.float64]
    ddq: NDArray[np.float64]
    ankle_right: NDArray[np.float64]
    ankle_left: NDArray[np.float64]
    hip: NDArray[np.float64]
    com: NDArray[np.float64]
    dcom: NDArray[np.float64]
    zmp: NDArray[np.float64]
    margin: NDArray[np.float64]
    foot_pitch: NDArray[np.float64]
    phase: NDArray[np.int64]
    stance_flags: NDArray[np.bool_]
    polygon_index: NDArray[np.int64]
    polygons: tuple[NDArray[np.float64], ...]
    footsteps: tuple[Footstep, ...]
    n_steps: int
    J: float
    J_s: float
    J_d: float

    def support_polygon(self, k: int) -> NDArray[np.float64]:
        """Support polygon of sample ``k``, (M, 2) counter-clockwise [m]."""
        return self.polygons[int(self.polygon_index[k])]

    @property
    def zmp_in_support_fraction(self) -> float:
        """Fraction of samples whose planned ZMP is inside the support polygon [-]."""
        return float(np.mean(self.margin > 0.0))

    @property
    def min_zmp_margin(self) -> float:
        """Smallest signed ZMP margin over the plan [m]."""
        return float(self.margin.min())

    @property
    def ds_margin(self) -> NDArray[np.float64]:
        """Per sample :func:`double_support_margin` of the planned ZMP [m]."""
        return double_support_margin(self.zmp[:, 1], self.ankle_right[:, 1],
                                     self.ankle_left[:, 1], self.stance_flags)

    @property
    def min_ds_margin(self) -> float:
        """Smallest :attr:`ds_margin` over the plan [m]."""
        return float(self.ds_margin.min())


def double_support_margin(zmp_y: NDArray[np.float64], y_right: NDArray[np.float64],
                          y_left: NDArray[np.float64], stance_flags: NDArray[np.bool_]
                          ) -> NDArray[np.float64]:
    """How far inside the band between the two feet the planned ZMP stays in double support.

    Per sample with both feet on the ground, ``min(zmp_y - y_right, y_left - zmp_y)`` [m]:
    the ZMP's lateral distance from the nearer foot's centre line (the feet walk along x at
    fixed y). A negative value puts the ZMP beyond that foot's centre line: the other foot,
    a stance foot by the plan, is planned to carry (almost) nothing and lifts off unplanned
    (the start gait's push toward the first swing foot did this before the double-support
    penalty of :class:`~controller.gait.optimize.GaitCost`). ``+inf`` in single support.

    ``zmp_y``, ``y_right``, ``y_left`` (N,) [m]; ``stance_flags`` (N, 2) bool (right, left).
    """
    inside = np.minimum(np.asarray(zmp_y) - y_right, np.asarray(y_left) - zmp_y)
    return np.where(np.all(stance_flags, axis=1), inside, np.inf)


def sample_times(t_end: float, dt: float) -> NDArray[np.float64]:
    """Sample grid ``k·dt``, ``k = 0 .. round(t_end/dt)`` [s]."""
    return np.arange(round(t_end / dt) + 1) * dt


def support_of(config: GaitConfig, params: ExoParams, timeline: Timeline,
               t: NDArray[np.float64]) -> Support:
    """Phase, stance flags, support polygons and J centres at the times ``t``."""
    y = {"left": 0.5 * params.l_1, "right": -0.5 * params.l_1}
    rect = {s: foot_rectangle((0.0, y[s]), params.l_ff, params.l_fb, params.foot_width)
            for s in y}
    c_off = np.array([0.5 * (params.l_ff - params.l_fb), 0.0])
    n = t.shape[0]
    phase = np.zeros(n, dtype=np.int64)
    flags = np.ones((n, 2), dtype=bool)
    index = np.zeros(n, dtype=np.int64)
    centre = np.zeros((n, 2))
    polygons: list[NDArray[np.float64]] = []
    pos = {"left": 0.0, "right": 0.0}

    def add(feet: list[str], mask: NDArray[np.bool_]) -> None:
        rects = [rect[f] + np.array([pos[f], 0.0]) for f in feet]
        polygons.append(support_polygon(rects))
        index[mask] = len(polygons) - 1
        cs = [np.array([pos[f], y[f]]) + c_off for f in feet]
        centre[mask] = np.mean(cs, axis=0)

    first = timeline.swings[0]
    add(["left", "right"], t < first.t_lift)
    for s in timeline.swings:
        stance = "right" if s.side == "left" else "left"
        ds = (t >= s.t_start) & (t < s.t_lift)
        if s.index > 0:
            add(["left", "right"], ds)
        ss = (t >= s.t_lift) & (t < s.t_land)
        add([stance], ss)
        phase[ss] = 1 if stance == "right" else 2
        flags[ss, 0 if s.side == "right" else 1] = False
        pos[s.side] = s.x_to
    add(["left", "right"], t >= timeline.swings[-1].t_land)
    walking = (t >= first.t_start) & (t <= timeline.t_motion_end)
    return Support(phase, flags, index, tuple(polygons), centre, walking)


def kinematic_state(config: GaitConfig, params: ExoParams, knots: HipKnots,
                    ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                    t: NDArray[np.float64],
                    pitches: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
                    ) -> tuple[NDArray[np.float64], ...]:
    """``(hip, q, coms)`` at times ``t`` for given ankle positions (N, 3) each [m] and
    optional toe-down foot pitches (N,) each [rad]."""
    hip = hip_trajectory(knots, t)
    half = np.array([0.0, 0.5 * params.l_1, 0.0])
    a_r, a_l = ankles
    p_r, p_l = (None, None) if pitches is None else pitches
    q = leg_ik(params, hip - half, hip + half, a_r, a_l, t=t, pitch_right=p_r, pitch_left=p_l)
    return hip, q, segment_coms(params, q, hip, a_r, a_l)


def zmp_and_margin(params: ExoParams, support: Support, coms3: tuple[NDArray[np.float64], ...],
                   h: float, edges: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Multi-mass ZMP and its margin from CoMs at ``t - h, t, t + h`` [m].

    ``edges`` (from :func:`~controller.gait.zmp.polygon_edges`) may be passed precomputed.
    """
    cm, c0, cp = coms3
    acc = (cp - 2.0 * c0 + cm) / (h * h)
    zmp = multimass_zmp(segment_masses(params), c0, acc)
    if edges is None:
        edges = polygon_edges(support.polygons, support.polygon_index)
    return zmp, signed_margin_edges(zmp, *edges)


KNEE_STATIC_SHARE = 0.85
"""Largest share of the knee's torque limit the static single-support knee torque may take
(the rest is left for the dynamics: the default walk peaks ~17 % above its static value)."""


def static_knee_torque(params: ExoParams, d: float) -> float:
    """Static knee torque [N·m] of a stance leg with hip-ankle distance ``d`` [m].

    The weight above the knee (everything but one shank and foot) acts along the hip-ankle
    line; its lever about the knee is the knee's distance from that line.
    """
    segs = {sg.name: sg for sg in params.segments()}
    m = sum(sg.mass for sg in params.segments()) - segs["right_shank"].mass \
        - segs["right_foot"].mass
    l2, l3 = params.l_2, params.l_3
    a = (d * d + l2 * l2 - l3 * l3) / (2.0 * d)
    return m * GRAVITY * float(np.sqrt(max(l2 * l2 - a * a, 0.0)))


def body_scaled(config: GaitConfig, params: ExoParams) -> GaitConfig:
    """``config`` with ``z_h`` for the wearer and load of ``params`` (``scale_to_body``).

    1. Leg length: ``l_fh + (z_h - l_fh0)·(l_2 + l_3)/(l_2 + l_3)_0`` (``0``: the values of
       ``ExoParams()``), the same knee bend for every wearer.
    2. Load: if the static single-support knee torque (:func:`static_knee_torque`) would
       exceed :data:`KNEE_STATIC_SHARE` of the knee's limit, the knee straightens (z_h rises)
       until it does not.

    Unchanged with ``scale_to_body = false``, and for the default wearer and load.
    """
    if not config.scale_to_body:
        return config
    ref = ExoParams()
    z_h = config.z_h
    if (params.l_2, params.l_3, params.l_fh) != (ref.l_2, ref.l_3, ref.l_fh):
        z_h = params.l_fh + (z_h - ref.l_fh) * (params.l_2 + params.l_3) / (ref.l_2 + ref.l_3)
    d_max = 0.98 * (params.l_2 + params.l_3)  # keep off the stretched-knee singularity
    limit = KNEE_STATIC_SHARE * params.tau_max[2]
    d = z_h - params.l_fh
    if static_knee_torque(params, d) > limit:
        lo, hi = d, d_max
        for _ in range(40):  # bisection: the lever shrinks as the knee straightens
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if static_knee_torque(params, mid) > limit else (lo, mid)
        z_h = params.l_fh + hi
    if config.terrain != "flat":
        z_h = _stair_hip_height(config.replace(z_h=z_h), params)
    return config if z_h == config.z_h else config.replace(z_h=z_h)


STAIR_MAX_STRETCH = 0.975
"""Largest planned hip-ankle distance on stairs, in units of thigh + shank [-] (the default
0.10 m stairs plan reaches 0.972; flat ground 0.923)."""


def max_stretch(config: GaitConfig, params: ExoParams) -> float:
    """Largest hip-ankle distance of either leg over the plan / (l_2 + l_3) [-], sampled at
    ``dt_opt`` (no IK, so also for unreachable plans)."""
    timeline = build_timeline(config, params)
    t = sample_times(timeline.t_end, config.dt_opt)
    knots = hip_knots(config, timeline, config.x_sd, config.x_ed, config.y_sd, config.y_ed)
    hip = hip_trajectory(knots, t)
    half = np.array([0.0, 0.5 * params.l_1, 0.0])
    d = max(float(np.linalg.norm(hip - half - ankle_trajectory(config, params, timeline,
                                                                 "right", t), axis=1).max()),
            float(np.linalg.norm(hip + half - ankle_trajectory(config, params, timeline,
                                                                 "left", t), axis=1).max()))
    return d / (params.l_2 + params.l_3)


def _stair_hip_height(config: GaitConfig, params: ExoParams) -> float:
    """``z_h``, lowered (more knee bend) until :func:`max_stretch` <= STAIR_MAX_STRETCH."""
    if max_stretch(config, params) <= STAIR_MAX_STRETCH:
        return config.z_h
    lo, hi = config.z_h - 0.5 * (params.l_2 + params.l_3), config.z_h
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if max_stretch(config.replace(z_h=mid), params) > \
            STAIR_MAX_STRETCH else (mid, hi)
    return lo


SWING_ANKLE_MARGIN = 0.015
"""Distance a swing foot's ankle pitch keeps from its dorsiflexion stop [rad]: where the
level foot would bring it closer, the foot pitches toe-down (:func:`trailing_pitch`). The
default wearer's plan keeps 0.017 rad and has no such pitch."""

TRAILING_PITCH_MAX = 0.3
"""Largest toe-down pitch :func:`trailing_pitch` gives a swing foot [rad]."""

_ANKLE_PITCH = {"right": (1, 1.0), "left": (8, -1.0)}
"""Per side: the ankle-pitch column of ``q`` and the sign of dorsiflexion (a toe-down pitch
φ moves it by ``-sign·φ``, :func:`~controller.gait.kinematics.leg_ik`)."""


def trailing_pitch(config: GaitConfig, params: ExoParams, timeline: Timeline,
                   t: NDArray[np.float64], q: NDArray[np.float64],
                   ankles: tuple[NDArray[np.float64], NDArray[np.float64]]
                   ) -> dict[str, list[tuple[NDArray[np.float64], NDArray[np.float64]]]]:
    """Knots ``(t, pitch)`` [s], [rad] of the extra toe-down pitch that keeps each swing
    foot's ankle :data:`SWING_ANKLE_MARGIN` off its dorsiflexion stop, per side.

    A foot lifted while still behind the hip (the closing half step, a short wearer's
    stride) and held level bends its ankle up to or past the stop. The ankle pitch is linear
    in the foot's pitch (``q2 - φ``, ``q9 + φ``), so the pitch needed is the excess itself;
    it is given as one rest-to-rest bump from lift-off to touchdown peaking where the
    excess does, scaled to cover the excess at every sample, at most
    :data:`TRAILING_PITCH_MAX` and no lower than keeps the toe above the terrain. Only
    in plans whose feet are otherwise held level (``stair_foot_pitch`` and
    ``stair_heel_off`` both 0, as on flat ground by default), and only on level swings:
    the stair terrains' own pitch rules keep their feet (on ``stairs_down``, where the
    level swings have no pitch rule, adding it there cut TDE-iPIDESMC's walk_success on
    harmonic drives from 10 to 5 of 16 walks, 4 starts x 0.10 / 0.15 m x 0 / 10 kg).
    Excess while the foot is on the ground is left alone (the summary's
    ``reference_margin_rad`` reports it).

    ``t`` (N,) [s]; ``q`` (N, 10) [rad] the plan with level feet; ``ankles`` (N, 3) each
    [m]. Empty lists where no swing needs a pitch.
    """
    out: dict[str, list[tuple[NDArray[np.float64], NDArray[np.float64]]]] = \
        {"right": [], "left": []}
    if config.stair_foot_pitch != 0.0 or config.stair_heel_off != 0.0:
        return out  # the stair rules shape the feet of this plan
    for s in timeline.swings:
        k = 0 if s.side == "right" else 1
        m = (t > s.t_lift) & (t < s.t_land)
        if s.g_to != s.g_from:
            continue
        col, sign = _ANKLE_PITCH[s.side]
        stop = params.q_max[col] if sign > 0.0 else -params.q_min[col]
        need = sign * q[m, col] - (stop - SWING_ANKLE_MARGIN)
        if not m.any() or need.max() <= 0.0:
            continue
        tm = t[m]
        tk = np.array([s.t_lift, tm[int(np.argmax(need))], s.t_land])
        bump = rest_to_rest(tk, np.array([0.0, 1.0, 0.0]))(tm)
        over = need > 0.0
        amp = float(np.max(need[over] / np.maximum(bump[over], 1e-3)))
        amp = min(amp, TRAILING_PITCH_MAX)
        for _ in range(30):  # the pitched toe stays above the terrain
            if sole_clearance(config, params, ankles[k][m], pitch=amp * bump).min() >= 0.0:
                break
            amp *= 0.8
        out[s.side].append((tk, amp * np.array([0.0, 1.0, 0.0])))
    return out


def with_trailing_pitch(knots: list[tuple[NDArray[np.float64], NDArray[np.float64]]],
                        pitch: NDArray[np.float64], tt: NDArray[np.float64]
                        ) -> NDArray[np.float64]:
    """``pitch`` (N,) [rad] plus the bumps of ``knots`` evaluated at times ``tt`` (N,) [s]."""
    out = pitch.copy()
    for tk, vk in knots:
        m = (tt > tk[0]) & (tt < tk[-1])
        out[m] += rest_to_rest(tk, vk)(tt[m])
    return out


def plan_gait(config: GaitConfig | None = None, params: ExoParams | None = None) -> GaitPlan:
    """Plan a gait: footsteps, splines, IK, multi-mass ZMP, margins and cost J.

    Parameters
    ----------
    config : GaitConfig, optional
        Planner parameters (default: the human-scale flat gait).
    params : ExoParams, optional
        Nominal model (default ``ExoParams()``).

    Raises
    ------
    ConfigError
        If ``H`` is not above the ankle height ``l_fh``.
    PlanningError
        If a target is unreachable (names the time and the leg) or the stairs do not fit.
    """
    config = GaitConfig() if config is None else config
    params = ExoParams() if params is None else params
    if config.H <= params.l_fh:
        raise ConfigError("gait.H", f"must be above the ankle height l_fh = "
                          f"{params.l_fh:.4f} m, got {config.H}")
    config = body_scaled(config, params)
    timeline = build_timeline(config, params)
    t = sample_times(timeline.t_end, config.dt)
    knots = hip_knots(config, timeline, config.x_sd, config.x_ed, config.y_sd, config.y_ed)
    base = []
    for off in (-H_DIFF, 0.0, H_DIFF):
        tt = t + off
        ank = (ankle_trajectory(config, params, timeline, "right", tt),
               ankle_trajectory(config, params, timeline, "left", tt))
        base.append((tt, ank, (foot_pitch(config, timeline, "right", tt),
                               foot_pitch(config, timeline, "left", tt))))
    states = [(ank, kinematic_state(config, params, knots, ank, tt, pitch), pitch)
              for tt, ank, pitch in base]
    extra = trailing_pitch(config, params, timeline, t, states[1][1][1], base[1][1])
    if extra["right"] or extra["left"]:  # re-solved with the trailing feet pitched
        states = []
        for tt, ank, pitch in base:
            pitch = (with_trailing_pitch(extra["right"], pitch[0], tt),
                     with_trailing_pitch(extra["left"], pitch[1], tt))
            states.append((ank, kinematic_state(config, params, knots, ank, tt, pitch), pitch))
    (a_r, a_l), (hip, q, com0), _ = states[1]
    qm, qp = states[0][1][1], states[2][1][1]
    support = support_of(config, params, timeline, t)
    zmp, margin = zmp_and_margin(params, support, tuple(s[1][2] for s in states), H_DIFF)
    m = segment_masses(params)
    com = (m[:, None] * com0).sum(axis=1) / m.sum()
    comm = (m[:, None] * states[0][1][2]).sum(axis=1) / m.sum()
    comp = (m[:, None] * states[2][1][2]).sum(axis=1) / m.sum()
    a, b = cost_weights(params.foot_width, params.foot_length)
    w = support.walking
    J_s, J_d = cost_J(zmp[w], support.centre[w], support.phase[w] > 0, a, b)
    y = {"left": 0.5 * params.l_1, "right": -0.5 * params.l_1}
    steps = [Footstep("right", 0.0, y["right"], params.l_fh, 0.0, 0.0),
             Footstep("left", 0.0, y["left"], params.l_fh, 0.0, 0.0)]
    steps += [Footstep(s.side, s.x_to, y[s.side], s.g_to + params.l_fh, 0.0, s.t_land)
              for s in timeline.swings]
    return GaitPlan(
        config=config, t=t, q=q, dq=(qp - qm) / (2 * H_DIFF),
        ddq=(qp - 2.0 * q + qm) / (H_DIFF * H_DIFF), ankle_right=a_r, ankle_left=a_l,
        hip=hip, com=com, dcom=(comp - comm) / (2 * H_DIFF), zmp=zmp, margin=margin,
        foot_pitch=np.stack(states[1][2], axis=-1),
        phase=support.phase, stance_flags=support.stance_flags,
        polygon_index=support.polygon_index, polygons=support.polygons,
        footsteps=tuple(steps), n_steps=len(timeline.swings), J=J_s + J_d, J_s=J_s, J_d=J_d)

"""Cartesian ankle and hip trajectories from the via-points of Eq. (12)-(14) and (19).

Ankles (Eq. 19, rigid sole): each foot rests flat between swings; a swing is a
:func:`~controller.gait.splines.rest_to_rest` spline through lift-off, apex and touchdown,
x and z separately: ``x: x_from → x_from + L_j → x_to``, ``z: g_from + l_fh → z_apex →
g_to + l_fh``, with ``L_j = L·(x_to - x_from)/(2 D_s)`` and ``z_apex = max(g_from, g_to)
+ H``. A swing that changes ground height (stairs) lifts first: via-points at
:data:`CLIMB_TAU` of the swing time with x progress :data:`CLIMB_X`; z via-points at
:data:`CLIMB_TAU_Z` put the sole ``stair_H`` above the highest tread under the first /
second part of the swing's path. Ankle y is fixed at ``±l_1/2``.
The right foot's swings are the left's delayed by ``T_c`` (plus the footprint shift).

Heel-off (``stair_heel_off`` > 0, swings down a stair): in the double support before the
swing the foot pivots about its toe edge, its toe-down pitch rising on a rest-to-rest
spline from 0 to ``stair_heel_off`` at lift-off, the ankle on the circle the toe edge
implies (:func:`pivot_ankle`); the swing starts from there, its pitch back to 0 at
:data:`CLIMB_PITCH_END`. Its second z via-point is the tread under the sole where the
x spline has the foot at that time (not the whole path's highest tread), so the ankle does
not rise above its lift-off height before it drops.

Hip (pelvis midpoint, level): one rest-to-rest spline per axis over the whole plan, C²
everywhere. Via-points per step ``j`` (times from the :class:`Timeline`):

- x (Eq. 12): ``x_rear + σ_j x_sd`` at the step start and ``x_rear + σ_j x_ed`` at
  lift-off, ``σ_j = (x_stance - x_rear)/D_s``; the start gait uses ``x_start`` at the end
  of its weight shift, the stop ``x_final + x_stop`` at the last touchdown and ``x_final`` at
  rest.
- y start / stop: the weight shift first moves the hip ``y_start`` toward the swing foot
  (at lift-off − ``T_d``) and then ``y_sd_start`` toward the stance foot at lift-off, like
  a steady double support; the last swing lands with the hip ``y_sd_stop`` toward its
  stance foot, which then goes to ``y_stop`` past the midline (at touchdown + ``T_d``) and
  then to 0. (Their own offsets, not ``y_sd``: with ``y_sd`` the start and stop could not
  keep the ZMP both inside the stance foot at the first lift-off / last touchdown and
  inside the feet in double support.)
- y (Eq. 13): ``-s y_sd`` at the step start, ``s y_sd`` at lift-off and ``s y_ed`` at the
  apex, ``s = ±1`` toward the stance foot (left = +y); 0 at rest. Eq. (14)'s zero lateral
  velocity at the apex holds by symmetry for a mid-swing apex (``T_o = (T_c+T_d)/2``).
- z: ``z_h`` above the stance ground at the apex, and above ``g_rear + stair_hip_lead·
  (g_stance - g_rear)`` at mid double support (constant ``z_h`` on flat ground).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller.gait.config import GaitConfig
from controller.gait.footsteps import Swing, Timeline, terrain_height
from controller.gait.splines import held, rest_to_rest
from plant_fmu.params import ExoParams

__all__ = ["CLIMB_TAU", "CLIMB_TAU_Z", "CLIMB_X", "HipKnots", "ankle_trajectory", "heel_off",
           "hip_knots", "hip_trajectory", "pivot_ankle", "swing_knots"]


CLIMB_TAU: tuple[float, float] = (0.35, 0.65)
"""Times of the two inner x via-points of a stair swing, fractions of the swing time [-]."""

CLIMB_X: tuple[float, float] = (0.15, 0.8)
"""Swing-ankle x progress at those via-points, fractions of the swing length [-]."""

CLIMB_TAU_Z: tuple[float, float] = (0.25, 0.65)
"""Times of the two inner z via-points of a stair swing, fractions of the swing time [-]."""

DESCEND_X: tuple[float, float] = (0.4, 0.98)
"""Swing-ankle x progress at the :data:`CLIMB_TAU` via-points of a swing down a stair:
the foot moves out over the lower tread before it drops (the heel clears the edge) [-]."""


def heel_off(config: GaitConfig, s: Swing) -> float:
    """Toe-down pitch of swing ``s``'s foot at lift-off [rad]: ``stair_heel_off`` for a
    swing down a stair, else 0 (the foot is flat until it lifts)."""
    return config.stair_heel_off if s.g_to < s.g_from else 0.0


def heel_off_pitch_knots(config: GaitConfig, s: Swing
                         ) -> tuple[tuple[NDArray[np.float64], NDArray[np.float64]], ...]:
    """Knots ``(t, pitch)`` [s], [rad] of a heel-off foot's toe-down pitch (rest-to-rest
    splines): in the double support from 0 to the lift-off pitch, then in the swing back
    to 0 at :data:`CLIMB_PITCH_END`. (Holding the pitch to mid-swing, tried, lowered the
    toe for longer and the clearance rule then lifted the foot 10 cm higher: worse knee
    margins.)"""
    sw, phi0 = s.t_land - s.t_lift, heel_off(config, s)
    return ((np.array([s.t_start, s.t_lift]), np.array([0.0, phi0])),
            (np.array([s.t_lift, s.t_lift + CLIMB_PITCH_END * sw]), np.array([phi0, 0.0])))


def pivot_ankle(params: ExoParams, x_toe: float, g: float, phi: NDArray[np.float64],
                dphi: NDArray[np.float64] | None = None,
                ddphi: NDArray[np.float64] | None = None, nu: int = 0
                ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Ankle ``(x, z)`` [m] (or their ``nu``-th time derivative) of a sole pitched toe-down
    by ``phi`` [rad] about its toe edge, which rests at ``(x_toe, g)`` [m]:
    ``x = x_toe - l_ff cos φ + l_fh sin φ``, ``z = g + l_ff sin φ + l_fh cos φ`` (the inverse
    of :func:`~controller.gait.footsteps.sole_clearance`'s sole points); ``dphi``,
    ``ddphi`` [rad/s, rad/s²] for ``nu`` = 1, 2."""
    c, sn = np.cos(phi), np.sin(phi)
    a, b = params.l_ff, params.l_fh
    dx, dz = a * sn + b * c, a * c - b * sn  # d(x, z)/dφ
    if nu == 0:
        return x_toe - a * c + b * sn, g + a * sn + b * c
    if nu == 1:
        return dx * dphi, dz * dphi
    return dz * dphi * dphi + dx * ddphi, -dx * dphi * dphi + dz * ddphi


def _lift_pose(config: GaitConfig, params: ExoParams, s: Swing) -> tuple[float, float]:
    """Ankle ``(x, z)`` [m] at lift-off of swing ``s`` (after its heel-off, if any)."""
    phi = heel_off(config, s)
    if phi == 0.0:
        return s.x_from, s.g_from + params.l_fh
    x, z = pivot_ankle(params, s.x_from + params.l_ff, s.g_from, np.array(phi))
    return float(x), float(z)


def swing_knots(config: GaitConfig, params: ExoParams, s: Swing
                ) -> tuple[NDArray[np.float64], ...]:
    """Via-points ``(t_x, x, t_z, z)`` of one swing [s], [m], [s], [m] (module docstring)."""
    x0, z0 = _lift_pose(config, params, s)
    z1 = s.g_to + params.l_fh
    if s.g_to == s.g_from:
        L_j = (config.L_apex * (s.x_to - s.x_from) / (2.0 * config.D_s) if config.D_s > 0.0
               else 0.0)
        t = np.array([s.t_lift, s.t_apex, s.t_land])
        x = np.array([s.x_from, s.x_from + L_j, s.x_to])
        return t, x, t, np.array([z0, max(s.g_from, s.g_to) + config.H, z1])
    # a stair swing lifts the foot before it moves forward, then sets it down from above
    sw, dx = s.t_land - s.t_lift, s.x_to - s.x_from
    t_x = np.concatenate([[s.t_lift], s.t_lift + np.asarray(CLIMB_TAU) * sw, [s.t_land]])
    prog = DESCEND_X if s.g_to < s.g_from else CLIMB_X
    x = np.concatenate([[x0], s.x_from + np.asarray(prog) * dx, [s.x_to]])
    t_z = np.concatenate([[s.t_lift], s.t_lift + np.asarray(CLIMB_TAU_Z) * sw, [s.t_land]])
    spans = [(s.x_from - params.l_fb, s.x_from + 0.5 * dx + params.l_ff),
             (s.x_from + 0.3 * dx - params.l_fb, s.x_to + params.l_ff)]
    pivots = heel_off(config, s) > 0.0
    if pivots:  # the sole where the foot is at t_z[2]
        x_b = float(rest_to_rest(t_x, x)(t_z[2]))
        spans[1] = (x_b - params.l_fb, x_b + params.l_ff)
    ground = [float(terrain_height(config, np.linspace(a, b, 50)).max()) for a, b in spans]
    z = np.array([z0, max(z0, ground[0] + params.l_fh + config.stair_H),
                  ground[1] + params.l_fh + config.stair_H, z1])
    if pivots:
        z = _clear_edges(config, params, s, t_x, x, t_z, z)
    return t_x, x, t_z, z


def _clear_edges(config: GaitConfig, params: ExoParams, s: Swing, t_x: NDArray[np.float64],
                 x: NDArray[np.float64], t_z: NDArray[np.float64], z: NDArray[np.float64]
                 ) -> NDArray[np.float64]:
    """The z via-points of a heel-off swing, raised where the sole (pitched as
    :func:`foot_pitch` has it) would come too close to the terrain: up to the first inner
    via-point no sole point may go below the terrain (the toe of a pitched foot dips as it
    starts forward), and a sole reaching past an edge keeps ``stair_H/4`` over the edge's
    upper tread; after it the sole stays ``stair_H/2`` above every tread higher than the
    landing tread while it passes over it [m]."""
    tt = np.linspace(s.t_lift, s.t_land, 241)
    ax = rest_to_rest(t_x, x)(tt)
    tk, vk = heel_off_pitch_knots(config, s)[1]
    pitch = held(rest_to_rest(tk, vk), tk[0], tk[-1], tt)
    u = np.linspace(-params.l_fb, params.l_ff, 61)[None, :]  # 4 mm apart
    c, sn = np.cos(pitch)[:, None], np.sin(pitch)[:, None]
    xs = ax[:, None] + c * u - sn * params.l_fh
    ground = terrain_height(config, xs)
    early = ((tt > s.t_lift) & (tt <= t_z[1]))[:, None] & np.ones(ground.shape, dtype=bool)
    late = (tt > t_z[1])[:, None] & (ground > s.g_to + 1e-9)
    top = ground.max(axis=1, keepdims=True)
    spans = early & (ground == top) & (ground.min(axis=1, keepdims=True) < top - 1e-9)
    z = z.copy()
    for _ in range(12):  # the spline is linear in z: a few rounds
        moved = False
        for i, mask, need in ((2, late, 0.5 * config.stair_H), (1, early, 0.0),
                              (1, spans, 0.25 * config.stair_H)):
            if not np.any(mask):
                continue
            zs = rest_to_rest(t_z, z)(tt)[:, None] - sn * u - c * params.l_fh
            short = float((need - (zs - ground)[mask]).max())
            if short > 1e-6:
                z[i] += short
                moved = True
        if not moved:
            break
    return z


def ankle_trajectory(config: GaitConfig, params: ExoParams, timeline: Timeline, side: str,
                     t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
    """Ankle position (``nu = 0``) or its ``nu``-th time derivative of one foot.

    Parameters
    ----------
    side : str
        ``"left"`` or ``"right"``.
    t : (N,) array_like [s]
    nu : int
        Derivative order (0, 1, 2).

    Returns
    -------
    (N, 3) ndarray [m], [m/s] or [m/s²]
    """
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape + (3,))
    if nu == 0:
        out[..., 1] = (0.5 if side == "left" else -0.5) * params.l_1
        out[..., 2] = params.l_fh
    for s in timeline.swings:
        if s.side != side:
            continue
        if heel_off(config, s) > 0.0:  # the foot pivots about its toe edge in the DS
            ds = (t >= s.t_start) & (t < s.t_lift)
            sp = rest_to_rest(*heel_off_pitch_knots(config, s)[0])
            td = t[ds]
            px, pz = pivot_ankle(params, s.x_from + params.l_ff, s.g_from, sp(td),
                                 sp(td, 1), sp(td, 2), nu)
            out[ds, 0], out[ds, 2] = px, pz
        tx, xk, tz, zk = swing_knots(config, params, s)
        m = t >= s.t_lift
        if not np.any(m):
            break
        sx, sz = rest_to_rest(tx, xk), rest_to_rest(tz, zk)
        out[m, 0] = held(sx, s.t_lift, s.t_land, t[m], nu)
        out[m, 2] = held(sz, s.t_lift, s.t_land, t[m], nu)
    return out


CLIMB_PITCH_END = 0.9
"""Fraction of a stair swing's time at which the foot is flat again [-]."""

FLAT_SWING_PITCH = 0.1
"""Largest toe-down pitch of a swing over flat ground when ``stair_foot_pitch`` is set [rad]."""


def foot_pitch(config: GaitConfig, timeline: Timeline, side: str, t: ArrayLike
               ) -> NDArray[np.float64]:
    """Toe-down pitch of one foot [rad], (N,): 0 on the ground; with ``stair_foot_pitch``
    non-zero a stair swing's pitch passes it at ``CLIMB_TAU_Z[0]`` of the swing (peaking at
    about 1.5 times it shortly after) and returns
    to 0 at :data:`CLIMB_PITCH_END` (a flat-ground swing to at most
    :data:`FLAT_SWING_PITCH`, at its apex, back to 0 at touchdown); rest-to-rest splines.
    This keeps the ankle pitch inside its limits while the lifted foot is still behind
    the body (used on stairs). With ``stair_heel_off`` non-zero a swing down a stair
    instead pitches the foot from 0 to ``stair_heel_off`` over its double support (heel-off
    about the toe edge) and back to 0 at :data:`CLIMB_PITCH_END` of the swing."""
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape)
    if config.stair_foot_pitch == 0.0 and config.stair_heel_off == 0.0:
        return out
    for s in timeline.swings:
        if s.side != side:
            continue
        sw = s.t_land - s.t_lift
        if heel_off(config, s) > 0.0:  # heel-off in the double support, level late in the swing
            for tk, vk in heel_off_pitch_knots(config, s):
                m = (t >= tk[0]) & (t < tk[-1])
                out[m] = rest_to_rest(tk, vk)(t[m])
            continue
        if config.stair_foot_pitch == 0.0:
            continue
        if s.g_to == s.g_from:  # over flat ground the toe is only H - l_fh up: less, later
            amp = min(config.stair_foot_pitch, FLAT_SWING_PITCH)
            tk = np.array([s.t_lift, s.t_apex, s.t_land])
        else:  # flat again shortly before the sole reaches the tread
            amp = config.stair_foot_pitch
            tk = s.t_lift + np.array([0.0, CLIMB_TAU_Z[0], CLIMB_PITCH_END]) * sw
        sp = rest_to_rest(tk, np.array([0.0, amp, 0.0]))
        m = (t > tk[0]) & (t < tk[-1])
        out[m] = sp(t[m])
    return out


@dataclass(frozen=True)
class HipKnots:
    """Hip via-points of the whole plan (times [s], values [m]); x and y depend on
    ``(x_sd, x_ed, y_sd, y_ed)``, z does not."""

    t_x: NDArray[np.float64]
    x: NDArray[np.float64]
    t_y: NDArray[np.float64]
    y: NDArray[np.float64]
    t_z: NDArray[np.float64]
    z: NDArray[np.float64]


def hip_knots(config: GaitConfig, timeline: Timeline, x_sd: float, x_ed: float,
              y_sd: float, y_ed: float) -> HipKnots:
    """Hip via-points for the given Eq. (12)-(13) parameters [m] (see module docstring)."""
    sw = timeline.swings
    t_x, xs = [sw[0].t_start, sw[0].t_lift], [0.0, config.x_start]
    s0 = sw[0].stance_sign
    t_y = [sw[0].t_start, sw[0].t_lift - config.T_d, sw[0].t_lift, sw[0].t_apex]
    ys = [0.0, -s0 * config.y_start, s0 * config.y_sd_start, s0 * y_ed]
    t_z, zs = [sw[0].t_start], [config.z_h]
    for s in sw[1:]:
        sigma = (s.x_stance - s.x_from) / config.D_s if config.D_s > 0.0 else 0.0
        t_x += [s.t_start, s.t_lift]
        xs += [s.x_from + sigma * x_sd, s.x_from + sigma * x_ed]
        sg = s.stance_sign
        t_y += [s.t_start, s.t_lift, s.t_apex]
        ys += [-sg * y_sd, sg * y_sd, sg * y_ed]
    for s in sw:
        t_z += [0.5 * (s.t_start + s.t_lift), s.t_apex]
        lead = config.stair_hip_lead
        zs += [config.z_h + (1.0 - lead) * s.g_from + lead * s.g_stance, config.z_h + s.g_stance]
    last = sw[-1]
    t_x += [last.t_land, timeline.t_motion_end]
    xs += [timeline.x_final + config.x_stop, timeline.x_final]
    t_y += [last.t_land, last.t_land + config.T_d, timeline.t_motion_end]
    ys += [last.stance_sign * config.y_sd_stop, -last.stance_sign * config.y_stop, 0.0]
    t_z += [timeline.t_motion_end]
    zs += [config.z_h + timeline.g_final]
    f = np.asarray
    return HipKnots(f(t_x), f(xs), f(t_y), f(ys), f(t_z), f(zs))


def hip_trajectory(knots: HipKnots, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
    """Hip (pelvis midpoint) position or its ``nu``-th derivative, (N, 3) [m, m/s, m/s²]."""
    t = np.asarray(t, dtype=float)
    out = np.empty(t.shape + (3,))
    for axis, (tk, vk) in enumerate(((knots.t_x, knots.x), (knots.t_y, knots.y),
                                     (knots.t_z, knots.z))):
        if np.all(vk == vk[0]):
            out[..., axis] = vk[0] if nu == 0 else 0.0
            continue
        out[..., axis] = held(rest_to_rest(tk, vk), tk[0], tk[-1], t, nu)
    return out

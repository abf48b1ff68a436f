"""A dynamically consistent walking reference from a gait plan (feed-forward compensation).

The planner's hip path (Eq. 12-14) is a spline through via-points; its multi-mass ZMP can
leave the support polygon (measured on the default plan: inside for 50 % of the samples,
minimum margin -0.10 m). A body that tracks such a hip path must fall, whatever the joint
controller. This module keeps the plan's footprints, timing and ankle paths and replaces
the hip's horizontal path by one whose ZMP stays in the support polygon:

1. ZMP reference from the footprints: at the stance foot's sole centre in single support,
   at the midpoint of both feet when standing, linear in between (double support).
2. CoM path by cart-table preview control of that ZMP (:mod:`.preview`).
3. With ``replan_com`` (or ``replan_com_stairs`` off flat ground): hip x, y corrected so that the multi-mass CoM of the nominal model
   (:func:`controller.gait.kinematics.segment_coms`) follows that CoM path (fixed-point
   iterations), joint angles from the planner's leg IK (Eq. 2-3) with the plan's
   toe-down foot pitch (``plan.foot_pitch``: on stairs it keeps the trailing ankle inside
   its limits while the lifted foot is still behind the body).
4. The sole tilt this plans for each foot (:func:`sole_tilt`), which the stabiliser's
   swing-sole levelling keeps instead of a level sole.

``dq`` and ``ddq`` are second-order central differences of ``q`` on the 1 ms grid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from controller.gait.kinematics import leg_ik, segment_coms, segment_masses
from controller.gait.planner import GaitPlan
from controller.gait.zmp import multimass_zmp, signed_margin
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.preview import preview_com
from plant_fmu.params import ExoParams

__all__ = ["WalkingReference", "replans_com", "sole_tilt", "walking_reference",
           "zmp_reference"]


@dataclass(frozen=True, eq=False)
class WalkingReference:
    """The reference the joint controllers track while walking (sampled at ``t``).

    Attributes
    ----------
    t : (N,) ndarray [s]
    q, dq, ddq : (N, 10) ndarray [rad], [rad/s], [rad/s²]
    hip : (N, 3) ndarray [m]
        Pelvis origin (hip midpoint).
    com, dcom : (N, 3) ndarray [m], [m/s]
        Nominal-model CoM and its velocity.
    zmp : (N, 2) ndarray [m]
        ZMP reference (inside the support polygon by construction).
    zmp_multimass : (N, 2) ndarray [m]
        Multi-mass ZMP (Eq. 7-8) of the corrected motion.
    margin : (N,) ndarray [m]
        Signed distance of ``zmp_multimass`` to the support polygon's edge.
    tilt : (N, 2, 2) ndarray [rad]
        Planned sole tilt [sample, foot (right, left), (pitch, roll)] (:func:`sole_tilt`).
    plan : GaitPlan
        The plan it was built from (footprints, ankle paths, phases, polygons).
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    dq: NDArray[np.float64]
    ddq: NDArray[np.float64]
    hip: NDArray[np.float64]
    com: NDArray[np.float64]
    dcom: NDArray[np.float64]
    zmp: NDArray[np.float64]
    zmp_multimass: NDArray[np.float64]
    margin: NDArray[np.float64]
    tilt: NDArray[np.float64]
    plan: GaitPlan


def _segments(phase: NDArray[np.int64]) -> list[tuple[int, int, int]]:
    """Runs of equal phase: ``(phase, k_first, k_last)``."""
    edges = np.flatnonzero(np.diff(phase)) + 1
    starts = np.concatenate(([0], edges))
    ends = np.concatenate((edges - 1, [phase.size - 1]))
    return [(int(phase[a]), int(a), int(b)) for a, b in zip(starts, ends)]


def zmp_reference(plan: GaitPlan, params: ExoParams, config: StabilizerConfig
                  ) -> NDArray[np.float64]:
    """ZMP reference per sample from the plan's footprints, (N, 2) [m] (module docstring)."""
    c_off = 0.5 * (params.l_ff - params.l_fb)
    t = plan.t
    ankles = (plan.ankle_right, plan.ankle_left)

    def centre(k: int, side: int) -> NDArray[np.float64]:
        a = ankles[side][k, :2]
        inset = config.zmp_inset_y * (1.0 if side == 0 else -1.0)
        return np.array([a[0] + c_off, a[1] + inset])

    def mid(k: int) -> NDArray[np.float64]:
        return 0.5 * (centre(k, 0) + centre(k, 1))

    knots_t: list[float] = [float(t[0])]
    knots_p: list[NDArray[np.float64]] = [mid(0)]
    runs = _segments(plan.phase)
    singles = [r for r in runs if r[0] != 0]
    if singles:
        t_first = float(t[singles[0][1]])
        knots_t.append(min(plan.config.t_rest, t_first))
        knots_p.append(mid(0))
    for ph, a, b in singles:
        side = 0 if ph == 1 else 1
        knots_t += [float(t[a]), float(t[b])]
        knots_p += [centre(a, side), centre(b, side)]
    if singles:
        t_last = float(t[singles[-1][2]])
        k_end = plan.t.size - 1
        t_settle = min(t_last + plan.config.T_stop, float(t[k_end]))
        knots_t += [t_settle, float(t[k_end])]
        knots_p += [mid(k_end), mid(k_end)]
    kt = np.array(knots_t)
    kp = np.array(knots_p)
    return np.column_stack([np.interp(t, kt, kp[:, 0]), np.interp(t, kt, kp[:, 1])])


def landing_offsets(plan: GaitPlan, config: StabilizerConfig) -> NDArray[np.float64]:
    """Vertical ankle-reference offsets (N, 2) [m], right and left, for the landing depth.

    For every touchdown (end of a single-support run) the landing foot's offset ramps
    (smoothstep, ``T_landing``) from 0 to ``-landing_depth`` up to the planned touchdown,
    holds it through the following double support and ramps back to 0 after it.
    """
    t = plan.t
    out = np.zeros((t.size, 2))
    d, T = config.landing_depth, config.T_landing
    if d <= 0.0:
        return out

    def ramp(x: NDArray[np.float64]) -> NDArray[np.float64]:
        x = np.clip(x, 0.0, 1.0)
        return x * x * (3.0 - 2.0 * x)

    runs = _segments(plan.phase)
    for n, (ph, a, b) in enumerate(runs):
        if ph == 0:
            continue
        swing = 1 if ph == 1 else 0  # right stance -> the left foot lands
        t_land = float(t[b])
        t_off = float(t[runs[n + 1][2]]) if n + 1 < len(runs) else float(t[-1])
        w = ramp((t - (t_land - T)) / T) * (1.0 - ramp((t - t_off) / T))
        out[:, swing] = np.minimum(out[:, swing], -d * w)
    return out


def replans_com(plan: GaitPlan, config: StabilizerConfig) -> bool:
    """Whether the reference replaces the plan's hip path by the preview-control one:
    ``config.replan_com``, or ``config.replan_com_stairs`` on a terrain other than flat."""
    return config.replan_com or (config.replan_com_stairs and plan.config.terrain != "flat")


def sole_tilt(params: ExoParams, q: NDArray[np.float64],
              foot_pitch: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sole tilt the joint angles ``q`` (N, 10) [rad] give each foot with a level pelvis,
    (N, 2, 2) [rad] [sample, foot (right, left), (pitch, roll)], in the convention of the
    stabiliser's measured sole tilt (``asin(-R[2, 0])``, ``atan2(R[2, 1], R[2, 2])`` of the
    foot's world rotation from :class:`~controller.stabilizer.estimator.ComEstimator`).

    Exactly 0 at samples where ``foot_pitch`` (N, 2) [rad] is 0 for both feet (flat feet:
    the sole is level by Eq. 2, and a flat walk's levelling is unchanged to the bit).
    """
    out = np.zeros((q.shape[0], 2, 2))
    est = ComEstimator(params)
    zero = np.zeros(3)
    for k in np.flatnonzero(np.any(foot_pitch != 0.0, axis=1)):
        est.estimate(q[k], zero, (zero, zero), (1.0, 1.0))
        for f in range(2):
            R = est.R_feet[f]
            out[k, f] = (np.arcsin(-np.clip(R[2, 0], -1.0, 1.0)), np.arctan2(R[2, 1], R[2, 2]))
    return out


def walking_reference(plan: GaitPlan, params: ExoParams,
                      config: StabilizerConfig) -> WalkingReference:
    """Build the walking reference from ``plan`` (see the module docstring).

    Parameters
    ----------
    plan : GaitPlan
        The planner's gait (footprints, ankle paths, hip height, phases).
    params : ExoParams
        Nominal model.
    config : StabilizerConfig
        Preview horizon, ZMP inset, fixed-point iterations.

    Returns
    -------
    WalkingReference
    """
    dt = float(plan.t[1] - plan.t[0])
    dz = landing_offsets(plan, config)
    a_r, a_l = plan.ankle_right.copy(), plan.ankle_left.copy()
    a_r[:, 2] += dz[:, 0]
    a_l[:, 2] += dz[:, 1]
    m = segment_masses(params)
    half = np.array([0.0, 0.5 * params.l_1, 0.0])

    def com_of(hip: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64],
                                                   NDArray[np.float64]]:
        q = leg_ik(params, hip - half, hip + half, a_r, a_l, t=plan.t,
                   pitch_right=plan.foot_pitch[:, 0], pitch_left=plan.foot_pitch[:, 1])
        segs = segment_coms(params, q, hip, a_r, a_l)
        return q, segs, (m[:, None] * segs).sum(axis=1) / m.sum()

    ground = np.minimum(plan.ankle_right[:, 2], plan.ankle_left[:, 2]) - params.l_fh
    z_c = float(np.median(plan.com[:, 2] - ground))
    zmp = zmp_reference(plan, params, config)
    c_des = preview_com(zmp, dt, z_c, config.preview_horizon, c0=plan.com[0, :2])
    replan = replans_com(plan, config)
    if not replan:
        zmp = plan.zmp.copy()
    hip = plan.hip.copy()
    if replan:
        q, segs, com = com_of(hip)
        hip[:, :2] += c_des - com[:, :2]
        for _ in range(config.com_iterations):
            q, segs, com = com_of(hip)
            hip[:, :2] += c_des - com[:, :2]
    q, segs, com = com_of(hip)
    dq = np.gradient(q, dt, axis=0, edge_order=2)
    ddq = np.gradient(dq, dt, axis=0, edge_order=2)
    acc = np.gradient(np.gradient(segs, dt, axis=0, edge_order=2), dt, axis=0, edge_order=2)
    zmp_mm = multimass_zmp(m, segs, acc)
    margin = np.empty(zmp_mm.shape[0])
    for k, poly in enumerate(plan.polygons):
        sel = plan.polygon_index == k
        if np.any(sel):
            margin[sel] = signed_margin(zmp_mm[sel], poly)
    return WalkingReference(t=plan.t, q=q, dq=dq, ddq=ddq, hip=hip, com=com,
                            dcom=np.gradient(com, dt, axis=0, edge_order=2), zmp=zmp,
                            zmp_multimass=zmp_mm, margin=margin,
                            tilt=sole_tilt(params, q, plan.foot_pitch), plan=plan)

"""Compiled kernels of the stabiliser: CoM estimate, re-anchoring IK, the whole step (private).

These are the stabiliser's only implementation (:class:`controller.stabilizer.Stabilizer`
packs their arguments). Each was written from a numpy form, now the test oracle
``tests/controller/stabilizer/reference_stabilizer.py``, operation by operation (bit for
bit where numpy runs OpenBLAS's Haswell kernels, to 1e-12 per step elsewhere:
:mod:`controller._jit`):

- :func:`estimate_com`: the D-H chain of Eq. 1 from the right ankle, seven segment CoMs,
  anchoring at the feet;
- :func:`reanchor_ik`: :func:`controller.gait.kinematics.leg_ik` (Eq. 2-3) for one sample,
  minus the unshifted reference IK, bounded;
- :func:`stabilizer_step`: both of the above, the swing-foot correction, re-anchoring with
  the double-support settling (:func:`_reanchor`), the ZMP target (DCM gains), the
  capture-point step adjustment (:func:`_step_adjust`), the ankle admittance, sole and
  pelvis levelling and the limits (:func:`_offsets`), on the packed
  arrays laid out by :data:`TAB`, :data:`CONST`, :data:`ICONST`, :data:`STATE`, :data:`OUT`.

Units: SI (m, rad); shapes in each docstring.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller._jit import njit
from controller._layout import Layout
from controller.stabilizer._linalg import clip, gemm, gemv3, rotation_rpy
from controller.stabilizer.contact import in_contact
from controller.stabilizer.stepping import capture_offset, clamp_footstep

__all__ = ["CONST", "ICONST", "OUT", "STATE", "TAB", "estimate_com", "reanchor_ik",
           "stabilizer_step"]


PIVOT_TILT = 1e-3
"""Planned sole pitch [rad] above which a loaded foot in a planned double support is on its
toe edge (heel-off, ``gait.stair_heel_off``): its pitch offset then keeps the planned tilt
(sole levelling) instead of steering its CoP."""


@njit
def estimate_com(q: NDArray[np.float64], rpy: NDArray[np.float64],
                 ankle_r: NDArray[np.float64], ankle_l: NDArray[np.float64],
                 w_r: float, w_l: float, dh: NDArray[np.float64], C: NDArray[np.float64],
                 R0: NDArray[np.float64], frames: NDArray[np.int64],
                 local: NDArray[np.float64], m: NDArray[np.float64], m_total: float,
                 work: NDArray[np.float64], R_feet: NDArray[np.float64],
                 feet_vector: NDArray[np.float64]) -> NDArray[np.float64]:
    """World CoM estimate (3,) [m] from ``q`` (10,) [rad], pelvis ``rpy`` (3,) [rad], the
    resting ankles (3,) [m] and the anchoring weights [N].

    ``dh`` (10, 3): α, a, offset of Table 1; ``C`` (11, 3, 3) D-H frame → body axes; ``R0``
    (3, 3) frame 0 → world; ``frames`` (7,), ``local`` (7, 3) [m], ``m`` (7,) [kg]: the
    segments. Writes ``R_feet`` (2, 3, 3) (world rotations of the right and left foot) and
    ``feet_vector`` (3,) [m]; ``work`` (15, 4, 4) is scratch.
    """
    T, A, P, S = work[11], work[12], work[13], work[14]
    T[:, :] = 0.0
    for i in range(4):
        T[i, i] = 1.0
    for f in range(11):
        if f > 0:  # T = T · (i-1)T_i, Eq. (1)
            i = f - 1
            al, a = dh[i, 0], dh[i, 1]
            th = q[i] + dh[i, 2]
            ca, sa, ct, st = math.cos(al), math.sin(al), math.cos(th), math.sin(th)
            A[0, 0], A[0, 1], A[0, 2], A[0, 3] = ct, -st, 0.0, a
            A[1, 0], A[1, 1], A[1, 2], A[1, 3] = st * ca, ct * ca, -sa, 0.0
            A[2, 0], A[2, 1], A[2, 2], A[2, 3] = st * sa, ct * sa, ca, 0.0
            A[3, 0], A[3, 1], A[3, 2], A[3, 3] = 0.0, 0.0, 0.0, 1.0
            gemm(T, A, P, False)
            T[:, :] = P
        # body transform of frame f: rotation R0 · R_f · C_f, origin R0 · p_f
        B = work[f]
        gemm(R0, T[:3, :3], S[:3, :3], False)
        gemm(S[:3, :3], C[f], B[:3, :3], False)
        gemv3(R0, T[0, 3], T[1, 3], T[2, 3], S[3, :3])
        B[:3, 3] = S[3, :3]
        B[3, :3] = 0.0
        B[3, 3] = 1.0
    # segment CoMs (np.einsum's two-lane sum) and their mass-weighted sum
    com = np.empty(3)
    for n in range(frames.shape[0]):
        Tn = work[frames[n]]
        for i in range(3):
            p0 = Tn[i, 0] * local[n, 0]
            p1 = Tn[i, 1] * local[n, 1]
            p2 = Tn[i, 2] * local[n, 2]
            e = 0.0 + (((0.0 + p0) + p2) + ((0.0 + p1) + 0.0))
            v = m[n] * (Tn[i, 3] + e)
            com[i] = v if n == 0 else com[i] + v
    for i in range(3):
        com[i] = com[i] / m_total
    a_left = work[10][:3, 3].copy()
    R_model = work[5][:3, :3]
    # pelvis attitude: model (right foot flat) -> world
    Rp = S[:3, :3]
    rotation_rpy(rpy[0], rpy[1], rpy[2], Rp)
    Rw = R_feet[0]
    gemm(Rp, R_model, Rw, True)
    gemm(Rw, work[10][:3, :3], R_feet[1], False)
    gemv3(Rw, a_left[0], a_left[1], a_left[2], feet_vector)
    # Python's max(w, 0.0) in the numpy path: the first argument unless the second is larger
    wr = 0.0 if 0.0 > w_r else w_r  # noqa: FURB136
    wl = 0.0 if 0.0 > w_l else w_l  # noqa: FURB136
    if wr + wl <= 0.0:
        wr = wl = 1.0
    est_r = np.empty(3)
    est_l = np.empty(3)
    gemv3(Rw, com[0], com[1], com[2], est_r)
    gemv3(Rw, com[0] - a_left[0], com[1] - a_left[1], com[2] - a_left[2], est_l)
    out = np.empty(3)
    for i in range(3):
        out[i] = (wr * (ankle_r[i] + est_r[i]) + wl * (ankle_l[i] + est_l[i])) / (wr + wl)
    return out


@njit
def _two_link(fwd: float, rho: float, l_a: float, l_b: float) -> float:
    """Cosine of the knee's deviation angle (as ``controller.gait.kinematics._two_link``);
    NaN when out of reach."""
    r2 = fwd * fwd + rho * rho
    c = (r2 - l_a * l_a - l_b * l_b) / (2.0 * l_a * l_b)
    if not (c <= 1.0 - 1e-12) or not (c >= -1.0):
        return math.nan
    return c


@njit
def reanchor_ik(hip: NDArray[np.float64], hip_shift: NDArray[np.float64],
                half: NDArray[np.float64], ankle_r: NDArray[np.float64],
                ankle_l: NDArray[np.float64], shift: NDArray[np.float64],
                corr: NDArray[np.float64], l2: float, l3: float, q_ik: NDArray[np.float64],
                max_delta: float, delta: NDArray[np.float64]) -> int:
    """Leg IK (Eq. 2-3, level pelvis, flat feet) of the shifted hip and footprints, minus
    the unshifted IK ``q_ik`` (10,) [rad], clipped to ± ``max_delta`` [rad] into ``delta``.

    ``hip`` (3,) [m] hip midpoint, ``hip_shift`` (2,) [m], ``half`` (3,) [m] hip midpoint →
    left hip, ``ankle_r``, ``ankle_l`` (3,) [m] planned ankles, ``shift`` (2, 2) [m] their
    x, y shifts, ``corr`` (2, 3) [m] the swing-foot corrections added to the shifted ankles.
    Returns 0, or 1 / 2 when the right / left ankle is out of reach (``delta`` then
    unchanged).
    """
    hx, hy, hz = hip[0] + hip_shift[0], hip[1] + hip_shift[1], hip[2] + 0.0
    # d = hip_right - ankle_right, e = ankle_left - hip_left
    d0 = (hx - half[0]) - ((ankle_r[0] + shift[0, 0]) + corr[0, 0])
    d1 = (hy - half[1]) - ((ankle_r[1] + shift[0, 1]) + corr[0, 1])
    d2 = (hz - half[2]) - ((ankle_r[2] + 0.0) + corr[0, 2])
    e0 = ((ankle_l[0] + shift[1, 0]) + corr[1, 0]) - (hx + half[0])
    e1 = ((ankle_l[1] + shift[1, 1]) + corr[1, 1]) - (hy + half[1])
    e2 = ((ankle_l[2] + 0.0) + corr[1, 2]) - (hz + half[2])
    q1 = math.atan2(-d1, d2)
    rho = math.hypot(d1, d2)
    c3 = _two_link(d0, rho, l3, l2)
    if math.isnan(c3):
        return 1
    q3 = -math.acos(c3)
    q2 = math.atan2(d0, rho) - math.atan2(l2 * math.sin(q3), l3 + l2 * math.cos(q3))
    q6 = math.atan2(e1, -e2)
    rho_l = math.hypot(e1, e2)
    c8 = _two_link(e0, rho_l, l2, l3)
    if math.isnan(c8):
        return 2
    q8 = math.acos(c8)
    q7 = -math.atan2(e0, rho_l) - math.atan2(l3 * math.sin(q8), l2 + l3 * math.cos(q8))
    qs = (q1, q2 - 0.0, q3, -q2 - q3, -q1, q6, q7, q8, -q7 - q8 + 0.0, -q6)
    for j in range(10):
        x = qs[j] - q_ik[j]
        # np.clip: NaN-propagating max, then min
        x = x if (math.isnan(x) or x > -max_delta) else -max_delta
        x = x if (math.isnan(x) or x < max_delta) else max_delta
        delta[j] = x
    return 0


@njit
def _swing_correction(rpy: NDArray[np.float64], ld: tuple[bool, bool],
                      ank: NDArray[np.float64], hip_ref: NDArray[np.float64],
                      hip_shift: NDArray[np.float64], pelvis: NDArray[np.float64],
                      a_left: NDArray[np.float64], R_model: NDArray[np.float64],
                      T_swing: float, lim: float, T_reanchor: float, dt: float,
                      scratch: NDArray[np.float64], sc: NDArray[np.float64]) -> None:
    """The swing-foot correction: update ``sc`` (2, 3) [m] in place.

    With foot ``s`` loaded and foot ``f`` not, the measured vector from ``s``'s ankle to
    the pelvis origin (nominal FK of ``q``, rotated by the measured pelvis roll and pitch;
    yaw is left out, the legs cannot steer it) gives where ``f``'s ankle must be relative
    to the pelvis to sit at its planned place relative to ``s``; expressed in the pelvis
    frame (the IK's frame) that is the IK target, and the correction is its difference to
    the planned one, low-passed with ``T_swing`` and bounded by ``lim``. Otherwise it fades
    with ``T_reanchor``.

    ``rpy`` (3,) [rad] measured pelvis attitude (yaw unused), ``ld`` the loaded feet,
    ``ank`` (2, 3) [m] the re-anchored ankles before this sample's re-anchoring,
    ``hip_ref`` (3,) [m] planned hip midpoint, ``hip_shift`` (2,) [m], ``pelvis`` (3,) [m],
    ``a_left`` (3,) [m] and ``R_model`` (3, 3): the estimator's pelvis origin, left ankle and
    pelvis rotation with the right foot flat at the origin; ``scratch`` (4, 4).
    """
    Rp = scratch[0:3, 0:3]
    rotation_rpy(rpy[0], rpy[1], 0.0, Rp)
    Rh = np.empty((3, 3))
    gemm(Rp, R_model, Rh, True)  # model (right foot flat) -> level world
    hip = np.empty(3)
    hip[0] = hip_ref[0] + hip_shift[0]
    hip[1] = hip_ref[1] + hip_shift[1]
    hip[2] = hip_ref[2] + 0.0
    v = np.empty(3)
    for f in range(2):
        s = 1 - f
        if ld[s] and not ld[f]:
            if s == 1:
                gemv3(Rh, pelvis[0] - a_left[0], pelvis[1] - a_left[1],
                       pelvis[2] - a_left[2], v)
            else:
                gemv3(Rh, pelvis[0] - 0.0, pelvis[1] - 0.0, pelvis[2] - 0.0, v)
            w0 = (ank[f, 0] - ank[s, 0]) - v[0]
            w1 = (ank[f, 1] - ank[s, 1]) - v[1]
            w2 = (ank[f, 2] - ank[s, 2]) - v[2]
            for i in range(3):
                # Rp.T @ w: numpy's own loop (not BLAS) for the transposed view
                m = ((0.0 + Rp[0, i] * w0) + Rp[1, i] * w1) + Rp[2, i] * w2
                corr = clip((hip[i] + m) - ank[f, i], -lim, lim)
                sc[f, i] += (corr - sc[f, i]) * dt / (T_swing + dt)
        else:
            for i in range(3):
                sc[f, i] -= sc[f, i] * dt / T_reanchor


# Packed arguments of stabilizer_step (few arguments: each costs ~0.1 µs of dispatch),
# declared once; the offsets below are generated from these tables.
TAB = Layout(("q", 10), ("dq", 10), ("ddq", 10), ("plan_r", 3), ("plan_l", 3), ("hip", 3),
             ("zmp", 2), ("com", 2), ("dcom", 2), ("stance", 2), ("q_ik", 10), ("t_rem", ()),
             ("tilt", (2, 2)))
"""``tab`` (N, TAB.width): the reference, one row per sample [rad, rad/s, rad/s², m]."""
CONST = Layout(("f_min", ()), ("T_vel", ()), ("K1", ()), ("K2", ()), ("k_ankle", ()),
               ("T_ankle", ()), ("T_level", ()), ("T_pelvis", ()), ("max_offset", ()),
               ("T_reanchor", ()), ("max_reanchor", ()), ("c_off", ()), ("box", 4),
               ("dt", ()), ("l2", ()), ("l3", ()), ("max_ik", ()), ("reanchor", ()),
               ("stairs", ()), ("T_swing", ()), ("max_swing", ()), ("T_settle", ()),
               ("signs", (3, 2, 2)), ("half", 3), ("q_lo", 10), ("q_hi", 10),
               ("dh", (10, 3)), ("C", (11, 3, 3)), ("R0", (3, 3)), ("local", (7, 3)),
               ("m", 7), ("m_total", ()), ("step_adjust", ()), ("omega", ()),
               ("step_gain", ()), ("step_deadband", ()), ("max_step", ()), ("step_length", ()),
               ("step_wmin", ()), ("step_wmax", ()), ("step_speed", ()), ("step_freeze", ()),
               ("step_reach", ()), ("contact", ()), ("contact_on", ()), ("contact_off", ()),
               ("force_diff", ()), ("k_force", ()), ("T_force", ()), ("max_force_z", ()),
               ("T_force_lp", ()))
"""``cf``: float constants (configuration, signs, geometry, the estimator's model)."""
ICONST = Layout(("idx", (2, 2, 2)), ("frames", 7))
"""``ci`` (int64): ankle and hip joint indices, the estimator's D-H frames."""
STATE = Layout(("offset", (2, 2)), ("hip_offset", (2, 2)), ("foot_shift", (2, 2)),
               ("hip_shift", 2), ("loaded", 2), ("ik_delta", 10), ("dcom", 3), ("c_last", 3),
               ("has_c_last", ()), ("feet_vector", 3), ("R_feet", (2, 3, 3)),
               ("swing_corr", (2, 3)), ("newest", ()), ("pelvis_model", 3),
               ("adjust", (2, 2)), ("aim", (2, 2)), ("step_delta", 10), ("contact", 2),
               ("dz_force", ()), ("f_lp", 2))
"""``st``: the stabiliser's state (:class:`~controller.stabilizer.Stabilizer` reads views)."""
OUT = Layout(("q_ref", 10), ("dq_ref", 10), ("ddq_ref", 10), ("com", 3), ("zmp_target", 2))
"""``out``: the step's results."""

(T_Q, T_DQ, T_DDQ, T_PLAN_R, T_PLAN_L, T_HIP, T_ZMP, T_COM, T_DCOM, T_STANCE,
 T_Q_IK, T_T_REM, T_TILT) = TAB.starts()
(P_F_MIN, P_T_VEL, P_K1, P_K2, P_K_ANKLE, P_T_ANKLE, P_T_LEVEL, P_T_PELVIS, P_MAX_OFFSET,
 P_T_REANCHOR, P_MAX_REANCHOR, P_C_OFF, P_BOX, P_DT, P_L2, P_L3, P_MAX_IK, P_REANCHOR,
 P_STAIRS, P_T_SWING, P_MAX_SWING, P_T_SETTLE, C_SIGNS, C_HALF, C_Q_LO, C_Q_HI, C_DH, C_C,
 C_R0, C_LOCAL, C_M, C_M_TOTAL, P_STEP_ADJUST, P_OMEGA, P_STEP_GAIN, P_STEP_DEADBAND,
 P_MAX_STEP, P_STEP_LENGTH, P_STEP_WMIN, P_STEP_WMAX, P_STEP_SPEED, P_STEP_FREEZE,
 P_STEP_REACH, P_CONTACT, P_CONTACT_ON, P_CONTACT_OFF, P_FORCE_DIFF, P_K_FORCE, P_T_FORCE,
 P_MAX_FORCE_Z, P_T_FORCE_LP) = CONST.starts()
I_IDX, I_FRAMES = ICONST.starts()
(S_OFFSET, S_HIP_OFFSET, S_FOOT_SHIFT, S_HIP_SHIFT, S_LOADED, S_IK_DELTA, S_DCOM, S_C_LAST,
 S_HAS_C_LAST, S_FEET_VECTOR, S_R_FEET, S_SWING_CORR, S_NEWEST, S_PELVIS_MODEL, S_ADJUST,
 S_AIM, S_STEP_DELTA, S_CONTACT, S_DZ_FORCE, S_F_LP) = STATE.starts()
O_Q_REF, O_DQ_REF, O_DDQ_REF, O_COM, O_ZMP_TARGET = OUT.starts()


@njit
def _reanchor(ld: tuple[bool, bool], ank: NDArray[np.float64], row: NDArray[np.float64],
              cf: NDArray[np.float64], st: NDArray[np.float64]) -> None:
    """Re-anchoring of :meth:`controller.stabilizer.Stabilizer.step`: footprint shifts at a
    touchdown (the measured minus the referenced foot-to-foot vector), double-support
    settling of the newest foot, relaxation of a swinging foot's shift, the loaded flags
    and the hip shift (state ``st`` updated in place).

    ``ld``: the loaded feet; ``ank`` (2, 3) [m]: the re-anchored ankles before this sample;
    ``row``: this sample's row of ``tab``.
    """
    dt = cf[P_DT]
    sh = st[S_FOOT_SHIFT:S_FOOT_SHIFT + 4].reshape((2, 2))
    feet_vector = st[S_FEET_VECTOR:S_FEET_VECTOR + 3]
    for f in range(2):
        if ld[f] and st[S_LOADED + f] == 0.0 and ld[1 - f]:
            for i in range(2):
                err = feet_vector[i] - (ank[1, i] - ank[0, i])
                sh[f, i] += err if f == 1 else -err
            st[S_NEWEST] = f
    nw = int(st[S_NEWEST])
    if cf[P_T_SETTLE] > 0.0 and ld[0] and ld[1] and nw >= 0:
        g = dt / cf[P_T_SETTLE]
        for i in range(2):
            err = (feet_vector[i] - (ank[1, i] - ank[0, i])) * g
            sh[nw, i] += err if nw == 1 else -err
    stairs = cf[P_STAIRS] != 0.0
    measured = cf[P_CONTACT] != 0.0  # contact handover: a swing is a foot out of contact
    for f in range(2):
        if (measured or row[T_STANCE + f] == 0.0) and not ld[f]:
            t0 = 0.0 if stairs else sh[1 - f, 0]
            t1 = 0.0 if stairs else sh[1 - f, 1]
            sh[f, 0] += (t0 - sh[f, 0]) * dt / cf[P_T_REANCHOR]
            sh[f, 1] += (t1 - sh[f, 1]) * dt / cf[P_T_REANCHOR]
    mr = cf[P_MAX_REANCHOR]
    for f in range(2):
        for i in range(2):
            sh[f, i] = clip(sh[f, i], -mr, mr)
    st[S_LOADED] = 1.0 if ld[0] else 0.0
    st[S_LOADED + 1] = 1.0 if ld[1] else 0.0
    plan_r = row[T_PLAN_R:T_PLAN_R + 3]
    plan_l = row[T_PLAN_L:T_PLAN_L + 3]
    d0 = plan_l[0] - plan_r[0]
    d1 = plan_l[1] - plan_r[1]
    zr = row[T_ZMP:T_ZMP + 2]
    num = (zr[0] - plan_r[0]) * d0 + (zr[1] - plan_r[1]) * d1
    dd = d0 * d0 + d1 * d1
    w = clip(num / (1e-12 if 1e-12 > dd else dd), 0.0, 1.0)  # noqa: FURB136 (max)
    hip_shift = st[S_HIP_SHIFT:S_HIP_SHIFT + 2]
    hip_shift[0] = (1.0 - w) * sh[0, 0] + w * sh[1, 0]
    hip_shift[1] = (1.0 - w) * sh[0, 1] + w * sh[1, 1]


@njit
def _pitch_error(R: NDArray[np.float64], ref: float) -> float:
    """Measured sole pitch ``asin(-R[2, 0])`` of the foot rotation ``R`` (3, 3) minus the
    planned ``ref`` [rad]."""
    return math.asin(-clip(R[2, 0], -1.0, 1.0)) - ref


@njit
def _offsets(F: tuple[float, float], ld: tuple[bool, bool], ank: NDArray[np.float64], p: NDArray[np.float64],
             zmp_ref: NDArray[np.float64], cop_r: NDArray[np.float64],
             cop_l: NDArray[np.float64], rpy: NDArray[np.float64], cf: NDArray[np.float64],
             ci: NDArray[np.int64], st: NDArray[np.float64], tilt_ref: NDArray[np.float64],
             planned_ds: bool, out: NDArray[np.float64]) -> None:
    """Ankle admittance (a loaded foot's CoP to its target), sole levelling (an unloaded
    foot: its sole tilt to the planned one), pelvis levelling through the stance hips, and
    the joint limits: adds the offsets and their rates to ``out``'s ``q_ref``/``dq_ref``
    (state ``st`` in place).

    ``F`` [N]: the foot loads; ``ld``: the loaded feet (``F > f_min``, or the contact
    state with ``contact_handover``); ``ank`` (2, 3) [m]: the re-anchored ankles; ``p``,
    ``zmp_ref`` (2,) [m]: the ZMP target and the (shifted) ZMP reference; CoPs (2,) [m];
    ``rpy`` (3,) [rad]; ``tilt_ref`` (4,) [rad]: this sample's planned sole tilt (``tab``'s
    ``tilt``, right pitch, right roll, left pitch, left roll); ``planned_ds``: both feet
    are planned down (a pitched foot is then on its toe edge, :data:`PIVOT_TILT`).
    """
    dt = cf[P_DT]
    signs = cf[C_SIGNS:C_SIGNS + 12].reshape((3, 2, 2))
    idx = ci[I_IDX:I_IDX + 8].reshape((2, 2, 2))
    offset = st[S_OFFSET:S_OFFSET + 4].reshape((2, 2))
    hip_offset = st[S_HIP_OFFSET:S_HIP_OFFSET + 4].reshape((2, 2))
    R_feet = st[S_R_FEET:S_R_FEET + 18].reshape((2, 3, 3))
    q_ref = out[O_Q_REF:O_Q_REF + 10]
    dq_ref = out[O_DQ_REF:O_DQ_REF + 10]
    rate = np.zeros((2, 2))
    for f in range(2):
        if ld[f]:
            cop = cop_r if f == 0 else cop_l
            want0 = (ank[f, 0] + cf[P_C_OFF]) + (p[0] - zmp_ref[0])
            want1 = ank[f, 1] + (p[1] - zmp_ref[1])
            tg0 = ank[f, 0] + clip(want0 - ank[f, 0], cf[P_BOX], cf[P_BOX + 1])
            tg1 = ank[f, 1] + clip(want1 - ank[f, 1], cf[P_BOX + 2], cf[P_BOX + 3])
            rate[f, 0] = signs[0, f, 0] * cf[P_K_ANKLE] * F[f] * (cop[0] - tg0)
            rate[f, 1] = signs[0, f, 1] * cf[P_K_ANKLE] * F[f] * (cop[1] - tg1)
            rate[f, 0] -= offset[f, 0] / cf[P_T_ANKLE]
            rate[f, 1] -= offset[f, 1] / cf[P_T_ANKLE]
            if planned_ds and cf[P_T_LEVEL] > 0.0 and abs(tilt_ref[2 * f]) > PIVOT_TILT:
                # on its toe edge (planned heel-off): the pitch keeps the planned tilt
                rate[f, 0] = signs[1, f, 0] * _pitch_error(R_feet[f], tilt_ref[2 * f]) \
                    / cf[P_T_LEVEL]
        elif cf[P_T_LEVEL] > 0.0:  # unloaded: keep the sole at its planned tilt
            R = R_feet[f]
            tilt0 = _pitch_error(R, tilt_ref[2 * f])
            tilt1 = math.atan2(R[2, 1], R[2, 2]) - tilt_ref[2 * f + 1]
            rate[f, 0] = signs[1, f, 0] * tilt0 / cf[P_T_LEVEL]
            rate[f, 1] = signs[1, f, 1] * tilt1 / cf[P_T_LEVEL]
        else:
            rate[f, 0] -= offset[f, 0] / cf[P_T_ANKLE]
            rate[f, 1] -= offset[f, 1] / cf[P_T_ANKLE]
    mo = cf[P_MAX_OFFSET]
    for f in range(2):
        for i in range(2):
            new = clip(offset[f, i] + dt * rate[f, i], -mo, mo)
            r = (new - offset[f, i]) / dt
            offset[f, i] = new
            q_ref[idx[0, f, i]] += new
            dq_ref[idx[0, f, i]] += r
    tilt = (rpy[1], rpy[0])  # pelvis (pitch, roll) [rad]
    for f in range(2):
        for i in range(2):
            if cf[P_T_PELVIS] > 0.0 and ld[f]:
                hr = signs[2, f, i] * tilt[i] / cf[P_T_PELVIS]
            else:
                hr = -hip_offset[f, i] / cf[P_T_ANKLE]
            new = clip(hip_offset[f, i] + dt * hr, -mo, mo)
            hr = (new - hip_offset[f, i]) / dt
            hip_offset[f, i] = new
            q_ref[idx[1, f, i]] += new
            dq_ref[idx[1, f, i]] += hr
    for j in range(10):
        q_ref[j] = clip(q_ref[j], cf[C_Q_LO + j], cf[C_Q_HI + j])


@njit
def _step_adjust(ld: tuple[bool, bool], ank: NDArray[np.float64], c: NDArray[np.float64],
                 zmp_ref: NDArray[np.float64], row: NDArray[np.float64],
                 cf: NDArray[np.float64], st: NDArray[np.float64]) -> None:
    """Capture-point step adjustment (:mod:`controller.stabilizer.stepping`): update the
    swing foot's footprint adjustment ``adjust`` (2, 2) [m] in place.

    Only in a planned (with ``contact_handover``: a measured) single support whose stance foot is loaded and whose swing foot is
    not, and more than ``step_freeze`` before the planned touchdown; elsewhere the
    adjustment is held (a touchdown hands it to the footprint shift, see
    :func:`stabilizer_step`). Per axis the DCM error ``e = (c - c_ref - hip_shift) + (ċ -
    ċ_ref)/ω`` beyond the stance sole's CoP room around ``zmp_ref`` gives the displacement
    (:func:`~controller.stabilizer.stepping.capture_offset`, bounded by ``max_step``); a
    displaced footprint is kept reachable from the stance ankle
    (:func:`~controller.stabilizer.stepping.clamp_footstep`), and the adjustment moves
    towards it so as to arrive within ``step_reach`` (or ``step_freeze`` before the planned
    touchdown, if that is sooner), at most at ``step_speed``.

    ``ld``: the loaded feet; ``ank`` (2, 3) [m]: the re-anchored ankles (with the
    adjustment); ``c`` (3,) [m]: the CoM estimate; ``zmp_ref`` (2,) [m]: the shifted ZMP
    reference; ``row``: this sample's row of ``tab``.
    """
    t_rem = row[T_T_REM]
    if t_rem <= cf[P_STEP_FREEZE]:
        return
    adj = st[S_ADJUST:S_ADJUST + 4].reshape((2, 2))
    sh = st[S_FOOT_SHIFT:S_FOOT_SHIFT + 4].reshape((2, 2))
    hip_shift = st[S_HIP_SHIFT:S_HIP_SHIFT + 2]
    dcom = st[S_DCOM:S_DCOM + 3]
    omega, mx, dt = cf[P_OMEGA], cf[P_MAX_STEP], cf[P_DT]
    measured = cf[P_CONTACT] != 0.0  # contact handover: single support as measured
    for f in range(2):
        s = 1 - f
        if not ((measured or (row[T_STANCE + f] == 0.0 and row[T_STANCE + s] != 0.0))
                and ld[s] and not ld[f]):
            continue
        plan_f = row[T_PLAN_L:T_PLAN_L + 3] if f == 1 else row[T_PLAN_R:T_PLAN_R + 3]
        want = np.zeros(2)
        moved = False
        for i in range(2):
            e = (c[i] - row[T_COM + i] - hip_shift[i]) + (dcom[i] - row[T_DCOM + i]) / omega
            edge_lo = ank[s, i] + cf[P_BOX + 2 * i] - zmp_ref[i]
            edge_hi = ank[s, i] + cf[P_BOX + 2 * i + 1] - zmp_ref[i]
            d = capture_offset(e, edge_lo, edge_hi, cf[P_STEP_DEADBAND], omega, t_rem,
                               cf[P_STEP_GAIN])
            want[i] = clip(d, -mx, mx)
            moved = moved or want[i] != 0.0
        if moved:
            b0 = plan_f[0] + sh[f, 0]
            b1 = plan_f[1] + sh[f, 1]
            dx, dy = clamp_footstep(b0 + want[0] - ank[s, 0], b1 + want[1] - ank[s, 1], f,
                                    cf[P_STEP_LENGTH], cf[P_STEP_WMIN], cf[P_STEP_WMAX])
            want[0] = (ank[s, 0] + dx) - b0
            want[1] = (ank[s, 1] + dy) - b1
        left = clip(t_rem - cf[P_STEP_FREEZE], dt, cf[P_STEP_REACH])
        v = cf[P_STEP_SPEED] * dt
        for i in range(2):
            adj[f, i] += clip((want[i] - adj[f, i]) * dt / left, -v, v)


@njit
def _hold_early_touchdown(held: tuple[bool, bool], row: NDArray[np.float64],
                          prev: NDArray[np.float64], st: NDArray[np.float64]) -> None:
    """Contact handover: a foot in contact during its planned swing (an early touchdown)
    stays where it landed (``held``: the feet in contact at this and the previous sample). The planned ankle's motion since the previous sample (``row``
    minus ``prev``, rows of ``tab``) is taken off the foot's footprint shift (x, y) and
    its swing correction (z, which then fades with ``T_reanchor`` as a loaded foot's does);
    state ``st`` in place, before the swing correction and re-anchoring of this sample.
    """
    sh = st[S_FOOT_SHIFT:S_FOOT_SHIFT + 4].reshape((2, 2))
    sc = st[S_SWING_CORR:S_SWING_CORR + 6].reshape((2, 3))
    for f in range(2):
        if held[f] and row[T_STANCE + f] == 0.0:
            a = T_PLAN_L if f == 1 else T_PLAN_R
            sh[f, 0] -= row[a] - prev[a]
            sh[f, 1] -= row[a + 1] - prev[a + 1]
            sc[f, 2] -= row[a + 2] - prev[a + 2]


@njit
def _force_difference(F_r: float, F_l: float, ld: tuple[bool, bool], ank: NDArray[np.float64],
                      p: NDArray[np.float64], cf: NDArray[np.float64],
                      st: NDArray[np.float64]) -> None:
    """Foot-force difference control (:attr:`StabilizerConfig.force_difference`): update
    the feet's IK-target height difference ``dz_force`` [m] (left minus right) in place.

    In double support (``ld`` both) the right foot's desired share of ``F_r + F_l`` [N] is
    ``1 - w``, ``w`` the position of the ZMP target ``p`` (2,) [m] (the previous sample's)
    along the segment between the sole centres of the re-anchored ankles ``ank`` (2, 3)
    [m], clipped to [0, 1]; otherwise the difference relaxes with ``T_force``.
    """
    dt = cf[P_DT]
    f_lp = st[S_F_LP:S_F_LP + 2]
    a = dt / (cf[P_T_FORCE_LP] + dt)
    f_lp[0] += a * (F_r - f_lp[0])
    f_lp[1] += a * (F_l - f_lp[1])
    F_r = f_lp[0]
    F_l = f_lp[1]
    dz = st[S_DZ_FORCE]
    rate = -dz / cf[P_T_FORCE]
    if ld[0] and ld[1]:
        c_off = cf[P_C_OFF]
        d0 = ank[1, 0] - ank[0, 0]
        d1 = ank[1, 1] - ank[0, 1]
        dd = d0 * d0 + d1 * d1
        num = (p[0] - (ank[0, 0] + c_off)) * d0 + (p[1] - ank[0, 1]) * d1
        w = clip(num / (1e-12 if 1e-12 > dd else dd), 0.0, 1.0)  # noqa: FURB136 (max)
        total = F_r + F_l
        err = ((2.0 * w - 1.0) * total) - (F_l - F_r)  # desired minus measured F_l - F_r
        rate -= cf[P_K_FORCE] * err
    m = cf[P_MAX_FORCE_Z]
    st[S_DZ_FORCE] = clip(dz + dt * rate, -m, m)


@njit
def stabilizer_step(k: int, q: NDArray[np.float64], rpy: NDArray[np.float64],
                    F_r: float, F_l: float, cop_r: NDArray[np.float64],
                    cop_l: NDArray[np.float64], tab: NDArray[np.float64],
                    cf: NDArray[np.float64], ci: NDArray[np.int64], st: NDArray[np.float64],
                    work: NDArray[np.float64], out: NDArray[np.float64]) -> None:
    """One enabled step of :meth:`controller.stabilizer.Stabilizer.step` at reference
    sample ``k``.

    Measured: ``q`` (10,) [rad], ``rpy`` (3,) [rad], foot loads ``F_r``, ``F_l`` [N], CoPs
    (2,) [m]. ``tab`` (N, TAB.width): the reference per sample (:data:`TAB`); ``cf``, ``ci``:
    constants (:data:`CONST`, :data:`ICONST`); ``st`` (STATE.width,): the state, updated in
    place (:data:`STATE`); ``work`` (15, 4, 4): scratch of :func:`estimate_com`.

    Writes ``out`` (OUT.width,): ``q_ref``, ``dq_ref``, ``ddq_ref`` (10,) [rad, rad/s,
    rad/s²], the CoM estimate (3,) [m] and the ZMP target (2,) [m] (:data:`OUT`; filling
    preallocated memory is cheaper than returning new arrays to Python).
    """
    row = tab[k]
    sh = st[S_FOOT_SHIFT:S_FOOT_SHIFT + 4].reshape((2, 2))
    hip_shift = st[S_HIP_SHIFT:S_HIP_SHIFT + 2]
    dcom = st[S_DCOM:S_DCOM + 3]
    sc = st[S_SWING_CORR:S_SWING_CORR + 6].reshape((2, 3))
    pelvis = st[S_PELVIS_MODEL:S_PELVIS_MODEL + 3]
    plan_r = row[T_PLAN_R:T_PLAN_R + 3]
    plan_l = row[T_PLAN_L:T_PLAN_L + 3]
    dt = cf[P_DT]
    q_ref = out[O_Q_REF:O_Q_REF + 10]
    q_ref[:] = row[T_Q:T_Q + 10]
    out[O_DQ_REF:O_DQ_REF + 10] = row[T_DQ:T_DQ + 10]
    out[O_DDQ_REF:O_DDQ_REF + 10] = row[T_DDQ:T_DDQ + 10]
    ank = np.empty((2, 3))
    for i in range(2):
        ank[0, i] = plan_r[i] + sh[0, i]
        ank[1, i] = plan_l[i] + sh[1, i]
    ank[0, 2] = plan_r[2] + 0.0
    ank[1, 2] = plan_l[2] + 0.0
    stepping = cf[P_STEP_ADJUST] != 0.0
    adj = st[S_ADJUST:S_ADJUST + 4].reshape((2, 2))
    if stepping:
        for f in range(2):
            for i in range(2):
                ank[f, i] += adj[f, i]
    c = estimate_com(q, rpy, ank[0], ank[1], F_r, F_l, cf[C_DH:C_DH + 30].reshape((10, 3)),
                     cf[C_C:C_C + 99].reshape((11, 3, 3)), cf[C_R0:C_R0 + 9].reshape((3, 3)),
                     ci[I_FRAMES:I_FRAMES + 7], cf[C_LOCAL:C_LOCAL + 21].reshape((7, 3)),
                     cf[C_M:C_M + 7], cf[C_M_TOTAL], work,
                     st[S_R_FEET:S_R_FEET + 18].reshape((2, 3, 3)),
                     st[S_FEET_VECTOR:S_FEET_VECTOR + 3])
    if cf[P_CONTACT] != 0.0:  # contact handover: the hysteresis contact state
        con = st[S_CONTACT:S_CONTACT + 2]
        was = (con[0] != 0.0, con[1] != 0.0)
        on, off = cf[P_CONTACT_ON], cf[P_CONTACT_OFF]
        ld = (in_contact(was[0], F_r, on, off), in_contact(was[1], F_l, on, off))
        con[0] = 1.0 if ld[0] else 0.0
        con[1] = 1.0 if ld[1] else 0.0
        if k > 0:
            _hold_early_touchdown((was[0] and ld[0], was[1] and ld[1]), row, tab[k - 1], st)
    else:
        ld = (F_r > cf[P_F_MIN], F_l > cf[P_F_MIN])
    # the estimator's pelvis origin with the right foot flat (ComEstimator.shape)
    half = cf[C_HALF:C_HALF + 3]
    gemv3(work[5][:3, :3], half[0], half[1], half[2], pelvis)
    for i in range(3):
        pelvis[i] = work[5][i, 3] + pelvis[i]
    swing = cf[P_T_SWING] > 0.0
    if swing:
        _swing_correction(rpy, ld, ank, row[T_HIP:T_HIP + 3], hip_shift, pelvis,
                          work[10][:3, 3], work[5][:3, :3], cf[P_T_SWING],
                          cf[P_MAX_SWING], cf[P_T_REANCHOR], dt, work[11], sc)
    force = cf[P_FORCE_DIFF] != 0.0
    if force:  # (the previous sample's ZMP target: this one's needs the re-anchoring)
        _force_difference(F_r, F_l, ld, ank, out[O_ZMP_TARGET:O_ZMP_TARGET + 2], cf, st)
        # the height difference rides on the swing corrections' z for the IK
        corr = sc.copy()
        corr[0, 2] -= 0.5 * st[S_DZ_FORCE]
        corr[1, 2] += 0.5 * st[S_DZ_FORCE]
    else:
        corr = sc
    reanchor = cf[P_REANCHOR] != 0.0
    landed = False
    if stepping:  # a touchdown: the adjusted footprint becomes the foot's shift
        for f in range(2):
            if ld[f] and st[S_LOADED + f] == 0.0:
                landed = True
                for i in range(2):
                    sh[f, i] += adj[f, i]
                    adj[f, i] = 0.0
    if reanchor or swing or force:
        if reanchor:
            _reanchor(ld, ank, row, cf, st)
        shifted = False  # any footprint shift or swing correction
        for f in range(2):
            for i in range(3):
                if (i < 2 and (sh[f, i] != 0.0 or adj[f, i] != 0.0)) or corr[f, i] != 0.0:
                    shifted = True
        if shifted:
            ik_delta = st[S_IK_DELTA:S_IK_DELTA + 10]
            if stepping:
                # the IK with and without the adjustment: the difference is the step's
                # joint motion, whose rate goes into dq_ref (the laws track rates)
                aimed = np.empty((2, 2))
                for f in range(2):
                    for i in range(2):
                        aimed[f, i] = sh[f, i] + adj[f, i]
                plain = np.zeros(10)
                reanchor_ik(row[T_HIP:T_HIP + 3], hip_shift, half, plan_r, plan_l, sh, corr,
                            cf[P_L2], cf[P_L3], row[T_Q_IK:T_Q_IK + 10], cf[P_MAX_IK],
                            plain)
            else:
                aimed = sh
            reanchor_ik(row[T_HIP:T_HIP + 3], hip_shift, half, plan_r, plan_l, aimed, corr,
                        cf[P_L2], cf[P_L3], row[T_Q_IK:T_Q_IK + 10], cf[P_MAX_IK],
                        ik_delta)
            for j in range(10):
                q_ref[j] = q_ref[j] + ik_delta[j]
            if stepping:
                sd = st[S_STEP_DELTA:S_STEP_DELTA + 10]
                dq_out = out[O_DQ_REF:O_DQ_REF + 10]
                for j in range(10):
                    d = ik_delta[j] - plain[j]
                    if not landed:  # (a landing moves the step into the shift: no motion)
                        dq_out[j] += (d - sd[j]) / dt
                    sd[j] = d
        for i in range(2):
            ank[0, i] = plan_r[i] + sh[0, i]
            ank[1, i] = plan_l[i] + sh[1, i]
            if stepping:
                ank[0, i] += adj[0, i]
                ank[1, i] += adj[1, i]
    if st[S_HAS_C_LAST] != 0.0:
        a = dt / (cf[P_T_VEL] + dt)
        for i in range(3):
            dcom[i] += a * ((c[i] - st[S_C_LAST + i]) / dt - dcom[i])
    st[S_C_LAST:S_C_LAST + 3] = c
    st[S_HAS_C_LAST] = 1.0
    out[O_COM:O_COM + 3] = c
    zmp_ref = np.empty(2)
    p = out[O_ZMP_TARGET:O_ZMP_TARGET + 2]
    for i in range(2):
        zmp_ref[i] = row[T_ZMP + i] + hip_shift[i]
        p[i] = (zmp_ref[i] + cf[P_K1] * (c[i] - row[T_COM + i] - hip_shift[i])
                + cf[P_K2] * (dcom[i] - row[T_DCOM + i]))
    if stepping:
        _step_adjust(ld, ank, c, zmp_ref, row, cf, st)
    aim = st[S_AIM:S_AIM + 4].reshape((2, 2))
    for f in range(2):  # an unloaded foot's aim: its footprint with the adjustment
        if not ld[f]:
            pf = plan_l if f == 1 else plan_r
            for i in range(2):
                aim[f, i] = (pf[i] + sh[f, i]) + adj[f, i]
    _offsets((F_r, F_l), ld, ank, p, zmp_ref, cop_r, cop_l, rpy, cf, ci, st,
             row[T_TILT:T_TILT + 4], row[T_STANCE] != 0.0 and row[T_STANCE + 1] != 0.0, out)

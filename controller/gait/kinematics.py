"""Leg inverse kinematics (Eq. 2-3) and segment centres of mass for the multi-mass ZMP.

Closed forms on top of :mod:`plant_fmu.kinematics` (the D-H chain of Table 1, used by the
tests to check IK∘FK = id). The pelvis is level and does not yaw, the feet are flat
(Eq. 2: ``q4 = -q2 - q3``, ``q5 = -q1``, ``q9 = -q7 - q8``, ``q10 = -q6``). World axes:
x forward, y left, z up.

Right leg (D-H joints 1-3, from the ankle up), with ``d = hip - ankle``:

.. math::

    q_1 = \\operatorname{atan2}(-d_y, d_z),\\quad \\rho = \\sqrt{d_y^2 + d_z^2},\\quad
    q_3 = -\\arccos\\frac{d_x^2 + \\rho^2 - l_2^2 - l_3^2}{2 l_2 l_3},\\quad
    q_2 = \\operatorname{atan2}(d_x, \\rho) - \\operatorname{atan2}(l_2 \\sin q_3,
    l_3 + l_2 \\cos q_3)

(Eq. 3 written in world axes: the paper's ``(x, y, z)`` in frame 0 is ``(d_z, -d_y, d_x)``;
shank pitch ``q2`` and thigh pitch ``q2 + q3`` from the vertical, forward positive.)

Left leg (joints 6-8, from the hip down), with ``e = ankle - hip``:

.. math::

    q_6 = \\operatorname{atan2}(e_y, -e_z),\\quad \\rho = \\sqrt{e_y^2 + e_z^2},\\quad
    q_8 = \\arccos\\frac{e_x^2 + \\rho^2 - l_2^2 - l_3^2}{2 l_2 l_3},\\quad
    q_7 = -\\operatorname{atan2}(e_x, \\rho) - \\operatorname{atan2}(l_3 \\sin q_8,
    l_2 + l_3 \\cos q_8)

(thigh pitch ``-q7`` and shank pitch ``-(q7 + q8)`` from the vertical, forward positive).
Knees bend forward: right-knee flexion negative, left-knee flexion positive.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller.errors import PlanningError
from plant_fmu.params import ExoParams

__all__ = [
    "SEGMENT_ORDER",
    "knee_positions",
    "leg_ik",
    "segment_coms",
    "segment_masses",
]

SEGMENT_ORDER: tuple[str, ...] = ("pelvis", "right_thigh", "right_shank", "right_foot",
                                  "left_thigh", "left_shank", "left_foot")
"""Order of the masses in :func:`segment_masses` / :func:`segment_coms` (= ExoParams.segments)."""


def _two_link(fwd: NDArray[np.float64], rho: NDArray[np.float64], l_a: float, l_b: float,
              leg: str, t: NDArray[np.float64] | None) -> NDArray[np.float64]:
    """Cosine of the knee's inner deviation angle; raises if a target is out of reach."""
    r2 = fwd * fwd + rho * rho
    c = (r2 - l_a * l_a - l_b * l_b) / (2.0 * l_a * l_b)
    bad = ~(c <= 1.0 - 1e-12) | ~(c >= -1.0)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        r = float(np.sqrt(r2.flat[i]))
        short = r - (l_a + l_b) if c.flat[i] > 0 else (abs(l_a - l_b) - r)
        time = None if t is None else float(np.broadcast_to(t, bad.shape).flat[i])
        raise PlanningError(f"{leg} ankle unreachable: hip-ankle distance {r:.4f} m, "
                            f"{abs(short):.4f} m beyond the leg's range "
                            f"[{abs(l_a - l_b):.4f}, {l_a + l_b:.4f}] m", time=time)
    return c


def leg_ik(params: ExoParams, hip_right: ArrayLike, hip_left: ArrayLike,
           ankle_right: ArrayLike, ankle_left: ArrayLike,
           t: ArrayLike | None = None, pitch_right: ArrayLike | None = None,
           pitch_left: ArrayLike | None = None) -> NDArray[np.float64]:
    """Joint angles of both legs for a level pelvis and flat feet (Eq. 2-3).

    Parameters
    ----------
    params : ExoParams
        Nominal model (``l_2``, ``l_3``).
    hip_right, hip_left, ankle_right, ankle_left : (..., 3) array_like [m]
        World positions of the hip joints and ankle joints.
    t : (...) array_like [s], optional
        Sample times, only used to name the time of an unreachable target.
    pitch_right, pitch_left : (...) array_like [rad], optional
        Toe-down pitch of a (swing) foot in its leg's plane; the foot's rotation is then
        ``R_x(ψ) R_y(φ) R_x(-ψ)`` (ψ the leg's roll) and Eq. (2) becomes
        ``q4 = -q2 - q3 - φ_r``, ``q9 = -q7 - q8 + φ_l``. Default 0 (flat feet).

    Returns
    -------
    q : (..., 10) ndarray [rad]
        Joint angles in Table 1 numbering and D-H sign convention.

    Raises
    ------
    PlanningError
        If a hip-ankle distance is outside the leg's range (names time, leg, distance).
    """
    l2, l3 = params.l_2, params.l_3
    tt = None if t is None else np.asarray(t, dtype=float)
    d = np.asarray(hip_right, dtype=float) - np.asarray(ankle_right, dtype=float)
    e = np.asarray(ankle_left, dtype=float) - np.asarray(hip_left, dtype=float)
    q = np.empty(np.broadcast_shapes(d.shape, e.shape)[:-1] + (10,))
    # right leg, from the ankle up
    q1 = np.arctan2(-d[..., 1], d[..., 2])
    rho = np.hypot(d[..., 1], d[..., 2])
    c3 = _two_link(d[..., 0], rho, l3, l2, "right", tt)
    q3 = -np.arccos(c3)
    q2 = np.arctan2(d[..., 0], rho) - np.arctan2(l2 * np.sin(q3), l3 + l2 * np.cos(q3))
    # left leg, from the hip down
    q6 = np.arctan2(e[..., 1], -e[..., 2])
    rho_l = np.hypot(e[..., 1], e[..., 2])
    c8 = _two_link(e[..., 0], rho_l, l2, l3, "left", tt)
    q8 = np.arccos(c8)
    q7 = -np.arctan2(e[..., 0], rho_l) - np.arctan2(l3 * np.sin(q8), l2 + l3 * np.cos(q8))
    phi_r = 0.0 if pitch_right is None else np.asarray(pitch_right, dtype=float)
    phi_l = 0.0 if pitch_left is None else np.asarray(pitch_left, dtype=float)
    q[..., 0], q[..., 1], q[..., 2] = q1, q2 - phi_r, q3
    q[..., 3], q[..., 4] = -q2 - q3, -q1
    q[..., 5], q[..., 6], q[..., 7] = q6, q7, q8
    q[..., 8], q[..., 9] = -q7 - q8 + phi_l, -q6
    return q


def _rot_xy(phi: NDArray[np.float64], beta: NDArray[np.float64],
            v: tuple[float, float, float],
            cs_phi: tuple[NDArray[np.float64], NDArray[np.float64]] | None = None
            ) -> NDArray[np.float64]:
    """``R_x(phi) R_y(beta) v`` for a constant body vector ``v``, vectorised → (..., 3).

    ``cs_phi`` may pass ``(cos phi, sin phi)`` precomputed.
    """
    cb, sb = np.cos(beta), np.sin(beta)
    cp, sp = (np.cos(phi), np.sin(phi)) if cs_phi is None else cs_phi
    ux = cb * v[0] + sb * v[2]
    uz = -sb * v[0] + cb * v[2]
    out = np.empty(np.shape(beta) + (3,))
    out[..., 0] = ux
    out[..., 1] = cp * v[1] - sp * uz
    out[..., 2] = sp * v[1] + cp * uz
    return out


def _leg_angles(q: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
    """Body rotations ``R_x(roll) R_y(pitch)`` of the legs' segments from ``q``.

    Returns right roll, right shank pitch, right thigh pitch, left roll, left shank pitch,
    left thigh pitch [rad] (right: ``-q3-q4``, ``-q4`` (= ``q2``, ``q2+q3`` for a flat foot);
    left: ``q7+q8``, ``q7``), with a level pelvis.
    """
    return (q[..., 0], -q[..., 2] - q[..., 3], -q[..., 3],
            q[..., 5], q[..., 6] + q[..., 7], q[..., 6])


def foot_pitches(q: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Toe-down pitch of the right and left foot in their legs' planes [rad] (level pelvis):
    ``φ_r = -(q2 + q3 + q4)``, ``φ_l = q7 + q8 + q9`` (0 when Eq. 2 holds)."""
    q = np.asarray(q, dtype=float)
    return -(q[..., 1] + q[..., 2] + q[..., 3]), q[..., 6] + q[..., 7] + q[..., 8]


def _foot_vec(psi: NDArray[np.float64], phi: NDArray[np.float64],
              v: tuple[float, float, float]) -> NDArray[np.float64]:
    """``R_x(psi) R_y(phi) R_x(-psi) v`` (a foot pitched in its leg's plane), (..., 3)."""
    c, s = np.cos(psi), np.sin(psi)
    w = np.stack([np.full_like(psi, v[0]), c * v[1] + s * v[2], -s * v[1] + c * v[2]],
                 axis=-1)
    cb, sb = np.cos(phi), np.sin(phi)
    u = np.stack([cb * w[..., 0] + sb * w[..., 2], w[..., 1], -sb * w[..., 0] + cb * w[..., 2]],
                 axis=-1)
    return np.stack([u[..., 0], c * u[..., 1] - s * u[..., 2], s * u[..., 1] + c * u[..., 2]],
                    axis=-1)


def knee_positions(params: ExoParams, q: ArrayLike, ankle_right: ArrayLike,
                   hip_left: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """World positions of the right and left knee [m], each (..., 3)."""
    q = np.asarray(q, dtype=float)
    phi_r, b_sr, _, phi_l, _, b_tl = _leg_angles(q)
    knee_r = np.asarray(ankle_right, dtype=float) + _rot_xy(phi_r, b_sr, (0.0, 0.0, params.l_3))
    knee_l = np.asarray(hip_left, dtype=float) + _rot_xy(phi_l, b_tl, (0.0, 0.0, -params.l_2))
    return knee_r, knee_l


def segment_masses(params: ExoParams) -> NDArray[np.float64]:
    """Masses of the seven segments in :data:`SEGMENT_ORDER` [kg], shape (7,)."""
    return np.array([s.mass for s in params.segments()])


def segment_coms(params: ExoParams, q: ArrayLike, hip_mid: ArrayLike,
                 ankle_right: ArrayLike, ankle_left: ArrayLike) -> NDArray[np.float64]:
    """World CoM positions of the seven segments (the multi-mass ZMP's masses).

    Segment CoM offsets are :class:`plant_fmu.params.Segment` ``com`` in body frames
    (world-aligned at the zero posture); the pelvis is level; a foot may be pitched in its
    leg's plane (see :func:`leg_ik`, :func:`foot_pitches`).

    Parameters
    ----------
    params : ExoParams
    q : (..., 10) array_like [rad]
        Joint angles from :func:`leg_ik`.
    hip_mid : (..., 3) array_like [m]
        Midpoint between the hip joints (pelvis body origin).
    ankle_right, ankle_left : (..., 3) array_like [m]

    Returns
    -------
    p : (..., 7, 3) ndarray [m]
        In :data:`SEGMENT_ORDER`.
    """
    q = np.asarray(q, dtype=float)
    hip_mid = np.asarray(hip_mid, dtype=float)
    a_r = np.asarray(ankle_right, dtype=float)
    a_l = np.asarray(ankle_left, dtype=float)
    half = np.array([0.0, 0.5 * params.l_1, 0.0])
    hip_r, hip_l = hip_mid - half, hip_mid + half
    phi_r, b_sr, b_tr, phi_l, b_sl, b_tl = _leg_angles(q)
    cs_r, cs_l = (np.cos(phi_r), np.sin(phi_r)), (np.cos(phi_l), np.sin(phi_l))
    knee_r = a_r + _rot_xy(phi_r, b_sr, (0.0, 0.0, params.l_3), cs_r)
    knee_l = hip_l + _rot_xy(phi_l, b_tl, (0.0, 0.0, -params.l_2), cs_l)
    pel, th_r, sh_r, ft_r, th_l, sh_l, ft_l = params.segments()
    out = np.empty(q.shape[:-1] + (7, 3))
    out[..., 0, :] = hip_mid + np.asarray(pel.com)
    out[..., 1, :] = hip_r + _rot_xy(phi_r, b_tr, th_r.com, cs_r)
    out[..., 2, :] = knee_r + _rot_xy(phi_r, b_sr, sh_r.com, cs_r)
    out[..., 4, :] = hip_l + _rot_xy(phi_l, b_tl, th_l.com, cs_l)
    out[..., 5, :] = knee_l + _rot_xy(phi_l, b_sl, sh_l.com, cs_l)
    for k, a, phi, pitch, foot in ((3, a_r, phi_r, foot_pitches(q)[0], ft_r),
                                   (6, a_l, phi_l, foot_pitches(q)[1], ft_l)):
        if np.any(pitch != 0.0):
            out[..., k, :] = a + _foot_vec(phi, pitch, foot.com)
        else:
            out[..., k, :] = a + np.asarray(foot.com)
    return out

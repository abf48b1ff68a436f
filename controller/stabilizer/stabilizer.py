"""The online ZMP/CoM stability compensation, the same for every joint controller.

Per sample ``k`` (period ``dt``), from measured ``q``, pelvis attitude and foot loads:

1. CoM estimate ``c`` (:class:`~.estimator.ComEstimator`) and its low-passed rate ``ċ``.
2. ZMP target moved by the CoM error (the paper's "real-time stability compensation"):

   .. math:: p = p_{ref} + K_1 (c - c_{ref}) + K_2 (\\dot c - \\dot c_{ref})

   by default the DCM law (Englsberger 2015) ``K1 = 1 + k/ω``, ``K2 = K1/ω``, i.e.
   ``p = p_ref + (1 + k/ω)(ξ - ξ_ref)`` with ξ = c + ċ/ω, ω = sqrt(g / z_c)
   (:attr:`StabilizerConfig.dcm_gain` = k).

3. Each loaded foot's CoP target is its sole centre moved by the correction
   ``p - p_ref``, clipped to its sole (``cop_margin`` inside). In single support this is
   ``p`` clipped to the stance sole; in double support each foot keeps its own share (a
   rear foot is not driven onto its toe by a target that lies on the front foot).
4. Each loaded foot's ankle yields (admittance) so that its measured CoP follows the target:

   .. math:: \\dot\\theta = k\\,F_z\\,(\\mathrm{cop} - p_{foot}) - \\theta / T

   for ankle pitch (x) and roll (y), with the sign of each ankle measured on the plant
   (:data:`ANKLE_SIGN`: +q2 moves the right CoP to -x, +q9 the left to +x, +q1 the right
   to +y, +q10 the left to -y).
5. An unloaded (swing) foot's ankle offsets level its sole instead (its tilt from the
   measured pelvis attitude and ``q`` through the nominal FK), ``T_level``.
6. Optional (``T_pelvis`` > 0): the loaded legs' hip offsets keep the pelvis level.
7. Re-anchoring (``reanchor``): footprints and hip follow where the feet actually landed
   (:meth:`Stabilizer._reanchor`); with it the swing-foot correction (``T_swing``): an
   unloaded foot follows its planned position relative to the loaded one, measured through
   the pelvis IMU and the nominal FK (:meth:`Stabilizer._swing_correction`), so a tilted
   body does not land it high or late.
8. Joint references out: the walking reference plus the offsets (``dq_ref`` plus the
   ankle/hip offset rates; ``ddq_ref`` unchanged), clipped to the joint limits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller.errors import PlanningError
from controller.gait.kinematics import leg_ik
from controller.stabilizer._fast import FastStep
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator, rpy_matrix
from controller.stabilizer.preview import GRAVITY
from controller.stabilizer.reference import WalkingReference
from plant_fmu.params import ExoParams

__all__ = ["ANKLE_JOINTS", "ANKLE_SIGN", "HIP_JOINTS", "Stabilizer"]

ANKLE_SIGN = np.array([[1.0, -1.0], [-1.0, 1.0]])
"""Per foot (right, left) and axis (pitch, roll): +1 if increasing that ankle angle moves
the foot's CoP towards -x / -y, -1 if towards +x / +y (measured on the plant)."""

LEVEL_SIGN = np.array([1.0, -1.0])
"""Offset rate sign per foot that reduces its measured (pitch, roll) tilt (nominal FK:
right-foot (roll, pitch) = -(q1, q2), left-foot (roll, pitch) = (q10, q9) for a level pelvis)."""

ANKLE_JOINTS: tuple[tuple[int, int], tuple[int, int]] = ((2, 1), (9, 10))
"""(pitch, roll) joint numbers of the right and the left ankle (Table 1)."""

MAX_IK_DELTA = 0.2
"""Bound on the re-anchoring correction of each joint reference [rad]."""

HIP_JOINTS: tuple[tuple[int, int], tuple[int, int]] = ((4, 5), (7, 6))
"""(pitch, roll) joint numbers of the right and the left hip (Table 1)."""

HIP_SIGN = np.array([-1.0, 1.0])
"""Hip-offset rate sign per stance leg that reduces the pelvis (pitch, roll) tilt (nominal
FK: with the right foot fixed +q4/+q5 pitch/roll the pelvis up, with the left foot fixed
+q7/+q6 pitch/roll it down)."""


class Stabilizer:
    """ZMP/CoM stabiliser over a :class:`WalkingReference` (see the module docstring).

    Parameters
    ----------
    reference : WalkingReference
    params : ExoParams
        Nominal model (CoM estimate, sole size).
    config : StabilizerConfig
    dt : float
        Sample period [s] (the reference's grid step).
    """

    _use_kernel: bool = True
    """False: :meth:`step` runs :meth:`step_numpy` (a switch for checks of the kernel)."""

    def __init__(self, reference: WalkingReference, params: ExoParams,
                 config: StabilizerConfig, dt: float) -> None:
        self.ref = reference
        self.params = params
        self.config = config
        self.dt = float(dt)
        self._est = ComEstimator(params)
        plan = reference.plan
        self._ankles = (plan.ankle_right, plan.ankle_left)
        m = config.cop_margin
        self._box = (-params.l_fb + m, params.l_ff - m, -0.5 * params.foot_width + m,
                     0.5 * params.foot_width - m)
        self._idx = np.array([[j - 1 for j in pair] for pair in ANKLE_JOINTS])
        self._c_off = 0.5 * (params.l_ff - params.l_fb)
        self._q_lo = np.asarray(params.q_min, dtype=float)
        self._q_hi = np.asarray(params.q_max, dtype=float)
        self._half = np.array([0.0, 0.5 * params.l_1, 0.0])
        # the leg IK of the unshifted reference, once for all samples (re-anchoring adds
        # the difference to the shifted IK, so planned foot pitch etc. are kept)
        self._q_ik = leg_ik(params, reference.hip - self._half, reference.hip + self._half,
                            plan.ankle_right, plan.ankle_left)
        self._hip_idx = np.array([[j - 1 for j in pair] for pair in HIP_JOINTS])
        ground = np.minimum(plan.ankle_right[:, 2], plan.ankle_left[:, 2]) - params.l_fh
        z_c = float(np.median(reference.com[:, 2] - ground))  # [m]
        self.omega = float(np.sqrt(GRAVITY / z_c))  # LIPM natural frequency [1/s]
        K1 = config.K1 if config.K1 is not None else 1.0 + config.dcm_gain / self.omega
        self.K1 = float(K1)  # [-]
        self.K2 = float(config.K2 if config.K2 is not None else K1 / self.omega)  # [s]
        self._fast = FastStep(self, ANKLE_SIGN, LEVEL_SIGN, HIP_SIGN, MAX_IK_DELTA)
        self.reset()

    def reset(self) -> None:
        """Zero the ankle offsets and the CoM-rate filter."""
        self.offset = np.zeros((2, 2))  # [foot, (pitch, roll)] [rad]
        self.hip_offset = np.zeros((2, 2))  # [leg, (pitch, roll)] [rad]
        self.foot_shift = np.zeros((2, 2))  # [foot, (x, y)] re-anchored footprints [m]
        self.hip_shift = np.zeros(2)  # [m]
        self.swing_corr = np.zeros((2, 3))  # [foot, (x, y, z)] swing-foot IK correction [m]
        self._loaded = np.array([True, True])
        self._newest = -1  # foot that touched down last (-1: none yet)
        self._ik_delta = np.zeros(10)
        self.com = self.ref.com[0].copy()
        self.dcom = np.zeros(3)
        self.zmp_target = self.ref.zmp[0].copy()
        self._c_last: NDArray[np.float64] | None = None
        self._fast.pull()

    def step(self, k: int, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
             F_z: tuple[float, float], cop: tuple[NDArray[np.float64], NDArray[np.float64]]
             ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Joint references for sample ``k``: :meth:`step_numpy` compiled, the same numbers
        (:mod:`controller.stabilizer._fast`); arguments and results as there. The state
        arrays (``offset``, ``hip_offset``, ``foot_shift``, ``hip_shift``, ``swing_corr``,
        ``dcom``) are updated in place."""
        if not self._use_kernel:
            return self.step_numpy(k, q, pelvis_rpy, F_z, cop)
        return self._fast.step(k, q, pelvis_rpy, F_z, cop)

    def step_numpy(self, k: int, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                   F_z: tuple[float, float],
                   cop: tuple[NDArray[np.float64], NDArray[np.float64]]
                   ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Joint references for sample ``k`` (numpy reference of :meth:`step`).

        Parameters
        ----------
        k : int
            Sample index on the reference grid (held at the last sample beyond it).
        q : (10,) ndarray [rad]
        pelvis_rpy : (3,) ndarray [rad]
        F_z : (float, float) [N]
            Vertical load of the right and left foot.
        cop : pair of (2,) ndarray [m]
            Measured CoP of the right and left foot.

        Returns
        -------
        q_ref, dq_ref, ddq_ref : (10,) ndarray [rad], [rad/s], [rad/s²]
        """
        r = self.ref
        k = min(max(int(k), 0), r.t.size - 1)
        q_ref, dq_ref, ddq_ref = r.q[k].copy(), r.dq[k].copy(), r.ddq[k].copy()
        if not self.config.enabled:
            return q_ref, dq_ref, ddq_ref
        cfg, dt = self.config, self.dt
        plan_ankles = (self._ankles[0][k], self._ankles[1][k])
        sh = self.foot_shift
        ankles = (plan_ankles[0] + np.append(sh[0], 0.0), plan_ankles[1] + np.append(sh[1], 0.0))
        c = self._est.estimate_numpy(q, pelvis_rpy, ankles, F_z)
        if cfg.T_swing > 0.0:
            self._swing_correction(k, pelvis_rpy, F_z, ankles)
        if cfg.reanchor or cfg.T_swing > 0.0:
            q_ref = self._reanchor(k, F_z, ankles, q_ref)
            ankles = (plan_ankles[0] + np.append(sh[0], 0.0),
                      plan_ankles[1] + np.append(sh[1], 0.0))
        if self._c_last is not None:
            a = dt / (cfg.T_vel + dt)
            self.dcom += a * ((c - self._c_last) / dt - self.dcom)
        self._c_last = c
        self.com = c
        zmp_ref = r.zmp[k] + self.hip_shift
        p = (zmp_ref + self.K1 * (c[:2] - r.com[k, :2] - self.hip_shift)
             + self.K2 * (self.dcom[:2] - r.dcom[k, :2]))
        self.zmp_target = p
        x0, x1, y0, y1 = self._box
        rate = np.zeros((2, 2))
        for f in (0, 1):
            if F_z[f] > cfg.f_min:
                a = ankles[f]
                # the foot's own share: its sole centre moved by the ZMP-target correction
                want = np.array([a[0] + self._c_off, a[1]]) + (p - zmp_ref)
                target = np.array([a[0] + np.clip(want[0] - a[0], x0, x1),
                                   a[1] + np.clip(want[1] - a[1], y0, y1)])
                rate[f] = ANKLE_SIGN[f] * cfg.k_ankle * F_z[f] * (np.asarray(cop[f]) - target)
                rate[f] -= self.offset[f] / cfg.T_ankle
            elif cfg.T_level > 0.0:  # unloaded: keep the sole parallel to the ground
                R = self._est.R_feet[f]
                tilt = np.array([np.arcsin(-np.clip(R[2, 0], -1.0, 1.0)),
                                 np.arctan2(R[2, 1], R[2, 2])])  # (pitch, roll) [rad]
                rate[f] = LEVEL_SIGN[f] * tilt / cfg.T_level
            else:
                rate[f] -= self.offset[f] / cfg.T_ankle
        new = np.clip(self.offset + dt * rate, -cfg.max_ankle_offset, cfg.max_ankle_offset)
        rate = (new - self.offset) / dt
        self.offset = new
        q_ref[self._idx.ravel()] += new.ravel()
        dq_ref[self._idx.ravel()] += rate.ravel()
        # pelvis levelling through the stance hip(s)
        h_rate = np.zeros((2, 2))
        tilt = np.array([pelvis_rpy[1], pelvis_rpy[0]])  # (pitch, roll) [rad]
        for f in (0, 1):
            if cfg.T_pelvis > 0.0 and F_z[f] > cfg.f_min:
                h_rate[f] = HIP_SIGN[f] * tilt / cfg.T_pelvis
            else:
                h_rate[f] = -self.hip_offset[f] / cfg.T_ankle
        new_h = np.clip(self.hip_offset + dt * h_rate, -cfg.max_ankle_offset,
                        cfg.max_ankle_offset)
        h_rate = (new_h - self.hip_offset) / dt
        self.hip_offset = new_h
        q_ref[self._hip_idx.ravel()] += new_h.ravel()
        dq_ref[self._hip_idx.ravel()] += h_rate.ravel()
        np.clip(q_ref, self._q_lo, self._q_hi, out=q_ref)  # never command past a limit
        return q_ref, dq_ref, ddq_ref

    def _swing_correction(self, k: int, pelvis_rpy: NDArray[np.float64],
                          F_z: tuple[float, float],
                          ankles: tuple[NDArray[np.float64], NDArray[np.float64]]) -> None:
        """Update :attr:`swing_corr`: the unloaded foot's IK-target correction [m].

        With foot ``s`` loaded and foot ``f`` not, the measured vector from ``s``'s ankle to
        the pelvis origin (nominal FK of ``q``, rotated by the measured pelvis roll and
        pitch; yaw is left out, the legs cannot steer it) gives where ``f``'s ankle must be
        relative to the pelvis to sit at its planned place relative to ``s``; expressed in
        the pelvis frame (the IK's frame, level pelvis at the planned hip) that is the IK
        target, and the correction is its difference to the planned one, low-passed with
        ``T_swing`` and bounded by ``max_swing_correction``. Otherwise it fades with
        ``T_reanchor``.
        """
        cfg, dt, est = self.config, self.dt, self._est
        loaded = (F_z[0] > cfg.f_min, F_z[1] > cfg.f_min)
        Rp = rpy_matrix(float(pelvis_rpy[0]), float(pelvis_rpy[1]), 0.0)
        Rh = Rp @ est.R_model.T  # model (right foot flat at the origin) -> level world
        hip = self.ref.hip[k] + np.append(self.hip_shift, 0.0)
        lim = cfg.max_swing_correction
        for f in (0, 1):
            s = 1 - f
            if loaded[s] and not loaded[f]:
                anchor = est.a_left_model if s == 1 else 0.0
                v = Rh @ (est.pelvis_model - anchor)  # stance ankle -> pelvis, world [m]
                d = ankles[f] - ankles[s]  # planned stance ankle -> swing ankle [m]
                corr = np.clip(hip + Rp.T @ (d - v) - ankles[f], -lim, lim)
                self.swing_corr[f] += (corr - self.swing_corr[f]) * dt / (cfg.T_swing + dt)
            else:
                self.swing_corr[f] -= self.swing_corr[f] * dt / cfg.T_reanchor

    def _reanchor(self, k: int, F_z: tuple[float, float],
                  ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                  q_ref: NDArray[np.float64]) -> NDArray[np.float64]:
        """Move the footprints to where the feet landed; shift the joint reference to match.

        At a touchdown (a foot's load rises above ``f_min`` while the other foot is loaded)
        the landing foot's shift takes the difference between the measured foot-to-foot
        vector (nominal FK with the pelvis attitude, :attr:`ComEstimator.feet_vector`) and
        the referenced one. A swinging foot's shift relaxes (``T_reanchor``) towards the
        stance foot's on flat ground, so the next step keeps its planned length, and
        towards zero on stairs, whose treads are fixed in the world; the hip follows the
        feet, weighted by where the ZMP reference lies between them. The joint reference
        gets the difference of the leg IK (Eq. 2-3) with and without the shifts.
        """
        cfg, dt, r = self.config, self.dt, self.ref
        sh = self.foot_shift
        if not cfg.reanchor:
            return self._ik(k, q_ref)
        loaded = np.array([F_z[0] > cfg.f_min, F_z[1] > cfg.f_min])
        for f in (0, 1):
            if loaded[f] and not self._loaded[f] and loaded[1 - f]:
                err = (self._est.feet_vector - (ankles[1] - ankles[0]))[:2]
                sh[f] += err if f == 1 else -err
                self._newest = f
        if cfg.T_settle > 0.0 and loaded[0] and loaded[1] and self._newest >= 0:
            # double support: the newest foot's footprint keeps following the measured
            # foot-to-foot vector while it settles (a foot that slides after first contact)
            f = self._newest
            err = (self._est.feet_vector - (ankles[1] - ankles[0]))[:2] * (dt / cfg.T_settle)
            sh[f] += err if f == 1 else -err
        swing = ~r.plan.stance_flags[k]
        stairs = r.plan.config.terrain != "flat"
        for f in (0, 1):
            if swing[f] and not loaded[f]:
                # flat: keep the step length from the stance foot; stairs: the treads are
                # fixed in the world, so the swing foot goes back to its planned footprint
                target = np.zeros(2) if stairs else sh[1 - f]
                sh[f] += (target - sh[f]) * dt / cfg.T_reanchor
        np.clip(sh, -cfg.max_reanchor, cfg.max_reanchor, out=sh)
        self._loaded = loaded
        c_r = r.plan.ankle_right[k, :2]
        c_l = r.plan.ankle_left[k, :2]
        d = c_l - c_r
        w = float(np.clip(np.dot(r.zmp[k] - c_r, d) / max(float(np.dot(d, d)), 1e-12),
                          0.0, 1.0))
        self.hip_shift = (1.0 - w) * sh[0] + w * sh[1]
        return self._ik(k, q_ref)

    def _ik(self, k: int, q_ref: NDArray[np.float64]) -> NDArray[np.float64]:
        """``q_ref`` plus the leg-IK difference of the footprint/hip shifts and the
        swing-foot correction (bounded by :data:`MAX_IK_DELTA` per joint)."""
        r, sh, sc = self.ref, self.foot_shift, self.swing_corr
        if not np.any(sh) and not np.any(sc):
            return q_ref
        hip = r.hip[k]
        a_r, a_l = r.plan.ankle_right[k], r.plan.ankle_left[k]
        hs = np.append(self.hip_shift, 0.0)
        try:
            q1 = leg_ik(self.params, hip + hs - self._half, hip + hs + self._half,
                        a_r + np.append(sh[0], 0.0) + sc[0],
                        a_l + np.append(sh[1], 0.0) + sc[1])
        except PlanningError:  # a shifted foot out of reach: keep the last correction
            return q_ref + self._ik_delta
        # near a stretched knee the IK is steep: bound the correction per joint
        self._ik_delta = np.clip(q1 - self._q_ik[k], -MAX_IK_DELTA, MAX_IK_DELTA)
        return q_ref + self._ik_delta

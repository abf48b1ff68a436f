"""The stabiliser and its CoM estimate in numpy, as first written (test oracle).

The product runs one compiled implementation
(:func:`controller.stabilizer._kernels.stabilizer_step`, packed by
:class:`controller.stabilizer.Stabilizer`); this module keeps the numpy form of the same
law, vectorised and readable, so that the kernel can be checked against it step by step to
1e-12 (``tests/controller/stabilizer/test_kernels.py``). It uses the product's sign tables,
configuration and nominal model, and its own arithmetic throughout.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from controller.errors import PlanningError
from controller.gait.kinematics import leg_ik
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator, rpy_matrix
from controller.stabilizer.preview import GRAVITY
from controller.stabilizer.reference import WalkingReference
from controller.stabilizer.stabilizer import (
    ANKLE_JOINTS,
    ANKLE_SIGN,
    HIP_JOINTS,
    HIP_SIGN,
    LEVEL_SIGN,
    MAX_IK_DELTA,
)
from plant_fmu.kinematics import R_WORLD_FRAME0
from plant_fmu.params import ExoParams

__all__ = ["ReferenceComEstimator", "ReferenceStabilizer"]


class ReferenceComEstimator:
    """Whole-body CoM from ``q`` and the pelvis attitude (nominal model).

    Parameters
    ----------
    params : ExoParams
        Nominal model.
    """

    def __init__(self, params: ExoParams) -> None:
        self.params = params
        p = params
        # the model's constants (segments, D-H table, frame -> body axes) are the product's
        # (ComEstimator; checked against DART in test_estimator.py); the arithmetic is ours
        model = ComEstimator(params)
        self._frames = model.frames_used
        self._local, self._m, self._m_total = model.local, model.masses, model.m_total
        self._dh = [tuple(float(x) for x in row) for row in model.dh]
        self._C = model.C
        self._need = frozenset(int(i) for i in self._frames) | {5, 10}
        self.R_left_model = np.eye(3)
        self.R_feet = (np.eye(3), np.eye(3))
        """World rotations of the right and left foot from the last :meth:`estimate`."""
        self.feet_vector = np.zeros(3)
        """Left ankle minus right ankle in world axes [m] from the last :meth:`estimate`."""
        self._half = np.array([0.0, 0.5 * p.l_1, 0.0])
        self.pelvis_model = np.zeros(3)
        """Pelvis origin (hip midpoint) with the right foot flat at the origin [m] (last
        :meth:`shape`)."""
        self.a_left_model = np.zeros(3)
        """Left ankle with the right foot flat at the origin [m] (last :meth:`shape`)."""
        self.R_model = np.eye(3)
        """Pelvis rotation with the right foot flat (last :meth:`shape`)."""

    def frames(self, q: NDArray[np.float64]) -> dict[int, NDArray[np.float64]]:
        """Body transforms of :func:`plant_fmu.kinematics.body_frames_from_right_foot` for
        one posture, only for the D-H frames this estimator needs (dict frame → (4, 4)).

        The same D-H chain (Eq. 1) evaluated with scalar math for a single ``q`` (the
        vectorised version costs ~70 µs per call in the 1 ms loop); equal to it to rounding.
        """
        out: dict[int, NDArray[np.float64]] = {}
        need = self._need
        T = np.eye(4)
        if 0 in need:
            out[0] = self._body(T, 0)
        for i, (al, a, off) in enumerate(self._dh):
            th = float(q[i]) + off
            ca, sa, ct, st = math.cos(al), math.sin(al), math.cos(th), math.sin(th)
            T = T @ np.array(((ct, -st, 0.0, a), (st * ca, ct * ca, -sa, 0.0),
                              (st * sa, ct * sa, ca, 0.0), (0.0, 0.0, 0.0, 1.0)))
            if i + 1 in need:
                out[i + 1] = self._body(T, i + 1)
        return out

    def _body(self, T: NDArray[np.float64], i: int) -> NDArray[np.float64]:
        B = np.eye(4)
        B[:3, :3] = R_WORLD_FRAME0 @ T[:3, :3] @ self._C[i]
        B[:3, 3] = R_WORLD_FRAME0 @ T[:3, 3]
        return B

    def shape(self, q: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        """Model CoM, left ankle and pelvis rotation with the right foot flat at the origin.

        Also keeps the left foot's rotation in :attr:`R_left_model` (for the foot tilt).

        Returns
        -------
        com : (3,) ndarray [m], ankle_left : (3,) ndarray [m], R_pelvis : (3, 3) ndarray
        """
        F = self.frames(q)
        self.R_left_model = F[10][:3, :3].copy()
        self.pelvis_model = F[5][:3, 3] + F[5][:3, :3] @ self._half
        Tf = np.array([F[int(i)] for i in self._frames])
        pts = Tf[:, :3, 3] + np.einsum("nij,nj->ni", Tf[:, :3, :3], self._local)
        com = (self._m[:, None] * pts).sum(axis=0) / self._m_total
        return com, F[10][:3, 3].copy(), F[5][:3, :3].copy()

    def estimate(self, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
                 ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                 weights: tuple[float, float]) -> NDArray[np.float64]:
        """:meth:`controller.stabilizer.ComEstimator.estimate` in numpy (same arguments)."""
        com, a_left, R_model = self.shape(q)
        self.a_left_model, self.R_model = a_left, R_model
        R = rpy_matrix(*pelvis_rpy) @ R_model.T  # model (right foot flat) -> world
        self.R_feet = (R, R @ self.R_left_model)  # world rotations of the right, left foot
        self.feet_vector = R @ a_left  # left ankle minus right ankle, world axes [m]
        w_r, w_l = max(weights[0], 0.0), max(weights[1], 0.0)
        if w_r + w_l <= 0.0:
            w_r = w_l = 1.0
        est_r = ankles[0] + R @ com
        est_l = ankles[1] + R @ (com - a_left)
        return (w_r * est_r + w_l * est_l) / (w_r + w_l)


class ReferenceStabilizer:
    """:class:`controller.stabilizer.Stabilizer` in numpy (same arguments, same state
    attribute names)."""

    def __init__(self, reference: WalkingReference, params: ExoParams,
                 config: StabilizerConfig, dt: float) -> None:
        self.ref = reference
        self.params = params
        self.config = config
        self.dt = float(dt)
        self._est = ReferenceComEstimator(params)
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
        self.contact = np.array([True, True])  # contact_handover's hysteresis state
        self.dz_force = 0.0  # force_difference's height difference, left minus right [m]
        self.f_lp = np.zeros(2)  # its low-passed foot loads [N]
        self.com = self.ref.com[0].copy()
        self.dcom = np.zeros(3)
        self.zmp_target = self.ref.zmp[0].copy()
        self._c_last: NDArray[np.float64] | None = None


    def step(self, k: int, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
             F_z: tuple[float, float], cop: tuple[NDArray[np.float64], NDArray[np.float64]]
             ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """:meth:`controller.stabilizer.Stabilizer.step` in numpy (same arguments and
        results)."""
        r = self.ref
        k = min(max(int(k), 0), r.t.size - 1)
        q_ref, dq_ref, ddq_ref = r.q[k].copy(), r.dq[k].copy(), r.ddq[k].copy()
        if not self.config.enabled:
            return q_ref, dq_ref, ddq_ref
        cfg, dt = self.config, self.dt
        plan_ankles = (self._ankles[0][k], self._ankles[1][k])
        sh = self.foot_shift
        ankles = (plan_ankles[0] + np.append(sh[0], 0.0), plan_ankles[1] + np.append(sh[1], 0.0))
        c = self._est.estimate(q, pelvis_rpy, ankles, F_z)
        loaded = self._loaded_feet(k, F_z)
        if cfg.T_swing > 0.0:
            self._swing_correction(k, pelvis_rpy, loaded, ankles)
        if cfg.force_difference:
            self._force_difference(F_z, loaded, ankles)
        if cfg.reanchor or cfg.T_swing > 0.0 or cfg.force_difference:
            q_ref = self._reanchor(k, loaded, ankles, q_ref)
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
            if loaded[f]:
                a = ankles[f]
                # the foot's own share: its sole centre moved by the ZMP-target correction
                want = np.array([a[0] + self._c_off, a[1]]) + (p - zmp_ref)
                target = np.array([a[0] + np.clip(want[0] - a[0], x0, x1),
                                   a[1] + np.clip(want[1] - a[1], y0, y1)])
                rate[f] = ANKLE_SIGN[f] * cfg.k_ankle * F_z[f] * (np.asarray(cop[f]) - target)
                rate[f] -= self.offset[f] / cfg.T_ankle
                if (cfg.T_level > 0.0 and r.plan.stance_flags[k].all()
                        and abs(r.tilt[k, f, 0]) > 1e-3):  # heel-off: on the toe edge
                    R = self._est.R_feet[f]
                    pitch = np.arcsin(-np.clip(R[2, 0], -1.0, 1.0)) - r.tilt[k, f, 0]
                    rate[f, 0] = LEVEL_SIGN[f] * pitch / cfg.T_level
            elif cfg.T_level > 0.0:  # unloaded: keep the sole at its planned tilt
                R = self._est.R_feet[f]
                tilt = np.array([np.arcsin(-np.clip(R[2, 0], -1.0, 1.0)),
                                 np.arctan2(R[2, 1], R[2, 2])])  # (pitch, roll) [rad]
                tilt -= r.tilt[k, f]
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
            if cfg.T_pelvis > 0.0 and loaded[f]:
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

    def _loaded_feet(self, k: int, F_z: tuple[float, float]) -> NDArray[np.bool_]:
        """The loaded feet: ``F_z > f_min``, or with ``contact_handover`` the contact state
        (in above ``contact_on``, out below ``contact_off``); then a foot in contact at this
        and the previous sample during its planned swing has the planned ankle's motion
        since the previous sample taken off its footprint shift (x, y) and swing correction
        (z)."""
        cfg = self.config
        if not cfg.contact_handover:
            return np.array([F_z[0] > cfg.f_min, F_z[1] > cfg.f_min])
        was = self.contact.copy()
        now = np.array([F_z[f] > cfg.contact_on if not was[f] else not F_z[f] < cfg.contact_off
                        for f in (0, 1)])
        self.contact = now
        if k > 0:
            for f in (0, 1):
                if was[f] and now[f] and not self.ref.plan.stance_flags[k, f]:
                    d = self._ankles[f][k] - self._ankles[f][k - 1]
                    self.foot_shift[f] -= d[:2]
                    self.swing_corr[f, 2] -= d[2]
        return now

    def _force_difference(self, F_z: tuple[float, float], loaded: NDArray[np.bool_],
                          ankles: tuple[NDArray[np.float64], NDArray[np.float64]]) -> None:
        """Update :attr:`dz_force` (Kajita 2010's foot-force difference control): in double
        support the last ZMP target's place between the sole centres splits the (low-passed)
        total load, and the height difference integrates the error of the load
        difference; otherwise it relaxes."""
        cfg, dt = self.config, self.dt
        self.f_lp += dt / (cfg.T_force_filter + dt) * (np.asarray(F_z) - self.f_lp)
        f_r, f_l = self.f_lp
        rate = -self.dz_force / cfg.T_force
        if loaded[0] and loaded[1]:
            c_r = ankles[0][:2] + np.array([self._c_off, 0.0])
            d = ankles[1][:2] - ankles[0][:2]
            w = float(np.clip(np.dot(self.zmp_target - c_r, d) / max(float(d @ d), 1e-12),
                              0.0, 1.0))
            want = (2.0 * w - 1.0) * (f_r + f_l)  # the desired F_l - F_r [N]
            rate -= cfg.k_force * (want - (f_l - f_r))
        self.dz_force = float(np.clip(self.dz_force + dt * rate, -cfg.max_force_offset,
                                      cfg.max_force_offset))

    def _swing_correction(self, k: int, pelvis_rpy: NDArray[np.float64],
                          loaded: NDArray[np.bool_],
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

    def _reanchor(self, k: int, loaded: NDArray[np.bool_],
                  ankles: tuple[NDArray[np.float64], NDArray[np.float64]],
                  q_ref: NDArray[np.float64]) -> NDArray[np.float64]:
        """Move the footprints to where the feet landed; shift the joint reference to match.

        At a touchdown (a foot becomes loaded while the other foot is loaded)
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
        # contact handover: a swing is a foot out of contact, not a planned swing
        swing = np.ones(2, bool) if cfg.contact_handover else ~r.plan.stance_flags[k]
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
        r, sh, sc = self.ref, self.foot_shift, self.swing_corr.copy()
        sc[:, 2] += np.array([-0.5, 0.5]) * self.dz_force  # the force-difference heights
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

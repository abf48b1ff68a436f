"""The compiled stabiliser step: packs a :class:`Stabilizer` for the kernel (private).

:class:`FastStep` builds, once, the arrays that
:func:`controller.stabilizer._kernels.stabilizer_step` reads (the reference as one table
with a row per sample, the constants) and one state vector whose views *are* the
stabiliser's state attributes (``offset``, ``hip_offset``, ``foot_shift``, ``hip_shift``,
``swing_corr``, ``dcom``) and the estimator's ``R_feet``, ``feet_vector`` and
``pelvis_model`` (its ``a_left_model`` and ``R_model`` are views of the kernel's scratch). A step then costs one kernel
call (≈ 3 µs) instead of ≈ 80 small numpy calls, with the same numbers as
:meth:`Stabilizer.step_numpy` (:mod:`controller._jit` says to which bits).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from controller.stabilizer import _kernels as K
from plant_fmu.kinematics import R_WORLD_FRAME0

if TYPE_CHECKING:
    from controller.stabilizer.stabilizer import Stabilizer

__all__ = ["FastStep"]


class FastStep:
    """Packed arguments and state of the compiled step of one :class:`Stabilizer`.

    Parameters
    ----------
    stab : Stabilizer
        Its reference, configuration and constants are read here (after its ``__init__``
        has set them, before ``reset``).
    ankle_sign, level_sign, hip_sign : ndarray
        The sign tables of :mod:`controller.stabilizer.stabilizer`.
    max_ik_delta : float
        Bound on the re-anchoring correction [rad].
    """

    def __init__(self, stab: Stabilizer, ankle_sign: NDArray[np.float64],
                 level_sign: NDArray[np.float64], hip_sign: NDArray[np.float64],
                 max_ik_delta: float) -> None:
        self.stab = stab
        r, cfg, p, est = stab.ref, stab.config, stab.params, stab._est
        n = r.t.size
        tab = np.zeros((n, K.T_WIDTH))
        for col, a in ((K.T_Q, r.q), (K.T_DQ, r.dq), (K.T_DDQ, r.ddq),
                       (K.T_PLAN_R, r.plan.ankle_right), (K.T_PLAN_L, r.plan.ankle_left),
                       (K.T_HIP, r.hip), (K.T_ZMP, r.zmp), (K.T_COM, r.com[:, :2]),
                       (K.T_DCOM, r.dcom[:, :2]), (K.T_STANCE, r.plan.stance_flags),
                       (K.T_Q_IK, stab._q_ik)):
            tab[:, col:col + a.shape[1]] = a
        self.tab = tab
        cf = np.zeros(K.C_WIDTH)
        cf[:K.P_T_SETTLE + 1] = (
            cfg.f_min, cfg.T_vel, stab.K1, stab.K2, cfg.k_ankle, cfg.T_ankle, cfg.T_level,
            cfg.T_pelvis, cfg.max_ankle_offset, cfg.T_reanchor, cfg.max_reanchor,
            stab._c_off, *stab._box, stab.dt, p.l_2, p.l_3, max_ik_delta,
            1.0 if cfg.reanchor else 0.0, 1.0 if r.plan.config.terrain != "flat" else 0.0,
            cfg.T_swing, cfg.max_swing_correction, cfg.T_settle)
        signs = np.stack([ankle_sign, np.repeat(level_sign[:, None], 2, axis=1),
                          np.repeat(hip_sign[:, None], 2, axis=1)])
        for off, a in ((K.C_SIGNS, signs), (K.C_HALF, stab._half), (K.C_Q_LO, stab._q_lo),
                       (K.C_Q_HI, stab._q_hi), (K.C_DH, est._k_dh), (K.C_C, est._k_C),
                       (K.C_R0, R_WORLD_FRAME0), (K.C_LOCAL, est._local), (K.C_M, est._m)):
            flat = np.ravel(a)
            cf[off:off + flat.size] = flat
        cf[K.C_M_TOTAL] = est._m_total
        self.cf = cf
        ci = np.zeros(K.I_WIDTH, dtype=np.int64)
        ci[K.I_IDX:K.I_IDX + 8] = np.stack([stab._idx, stab._hip_idx]).ravel()
        ci[K.I_FRAMES:K.I_FRAMES + 7] = est._k_frames
        self.ci = ci
        self.st = np.zeros(K.S_WIDTH)
        self.work = np.zeros((15, 4, 4))
        self.out = np.zeros(K.O_WIDTH)
        self._last = n - 1

    def _view(self, start: int, shape: tuple[int, ...]) -> NDArray[np.float64]:
        size = int(np.prod(shape))
        return self.st[start:start + size].reshape(shape)

    def pull(self) -> None:
        """Copy the stabiliser's current state into the state vector and make its state
        attributes views of it again (after ``reset`` or a :meth:`Stabilizer.step_numpy`)."""
        s, st, est = self.stab, self.st, self.stab._est
        for start, name, shape in ((K.S_OFFSET, "offset", (2, 2)),
                                   (K.S_HIP_OFFSET, "hip_offset", (2, 2)),
                                   (K.S_FOOT_SHIFT, "foot_shift", (2, 2)),
                                   (K.S_HIP_SHIFT, "hip_shift", (2,)),
                                   (K.S_IK_DELTA, "_ik_delta", (10,)),
                                   (K.S_SWING_CORR, "swing_corr", (2, 3)),
                                   (K.S_DCOM, "dcom", (3,))):
            v = self._view(start, shape)
            v[...] = getattr(s, name)
            setattr(s, name, v)
        st[K.S_LOADED:K.S_LOADED + 2] = s._loaded
        st[K.S_NEWEST] = s._newest
        st[K.S_HAS_C_LAST] = 0.0 if s._c_last is None else 1.0
        if s._c_last is not None:
            st[K.S_C_LAST:K.S_C_LAST + 3] = s._c_last
        fv = self._view(K.S_FEET_VECTOR, (3,))
        fv[...] = est.feet_vector
        est.feet_vector = fv
        R = self._view(K.S_R_FEET, (2, 3, 3))
        R[0], R[1] = est.R_feet
        est.R_feet = (R[0], R[1])
        pm = self._view(K.S_PELVIS_MODEL, (3,))
        pm[...] = est.pelvis_model
        est.pelvis_model = pm
        self._est_views = (self.work[10][:3, 3], self.work[5][:3, :3])

    def step(self, k: int, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
             F_z: tuple[float, float], cop: tuple[NDArray[np.float64], NDArray[np.float64]]
             ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """:meth:`Stabilizer.step` (arguments and results as there)."""
        s = self.stab
        k = min(max(int(k), 0), self._last)
        if not s.config.enabled:
            row = self.tab[k]
            return (row[K.T_Q:K.T_Q + 10].copy(), row[K.T_DQ:K.T_DQ + 10].copy(),
                    row[K.T_DDQ:K.T_DDQ + 10].copy())
        if s.offset.base is not self.st or s.foot_shift.base is not self.st:
            self.pull()  # the state attributes were replaced (step_numpy, a caller)
        out = self.out
        K.stabilizer_step(k, _f64(q), _f64(pelvis_rpy), float(F_z[0]), float(F_z[1]),
                          _f64(cop[0]), _f64(cop[1]), self.tab, self.cf, self.ci, self.st,
                          self.work, out)
        s.com = s._c_last = out[K.O_COM:K.O_COM + 3].copy()
        s.zmp_target = out[K.O_ZMP_TARGET:K.O_ZMP_TARGET + 2].copy()
        s._loaded = self.st[K.S_LOADED:K.S_LOADED + 2] != 0.0
        s._newest = int(self.st[K.S_NEWEST])
        est = s._est
        est.a_left_model, est.R_model = self._est_views
        return (out[K.O_Q_REF:K.O_Q_REF + 10].copy(), out[K.O_DQ_REF:K.O_DQ_REF + 10].copy(),
                out[K.O_DDQ_REF:K.O_DDQ_REF + 10].copy())


def _f64(a: object) -> NDArray[np.float64]:
    """``a`` as a float64 array (no copy when it already is one)."""
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a
    return np.asarray(a, dtype=np.float64)

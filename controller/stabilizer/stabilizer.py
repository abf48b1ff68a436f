"""The online ZMP/CoM stability compensation, the same for every joint controller.

Per sample ``k`` (period ``dt``), from measured ``q``, pelvis attitude and foot loads:

0. With ``T_attitude`` > 0 and the IMU rate given, the pelvis attitude used below is the
   complementary filter of the reading and the rate (:mod:`~.attitude`).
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
5. An unloaded (swing) foot's ankle offsets keep its sole at the reference's planned
   tilt instead (level, except a toe-down pitch on stairs; the measured tilt from the
   pelvis attitude and ``q`` through the nominal FK), ``T_level``.
6. Optional (``T_pelvis`` > 0): the loaded legs' hip offsets keep the pelvis level.
7. Re-anchoring (``reanchor``): footprints and hip follow where the feet actually landed
   (:func:`~controller.stabilizer._kernels._reanchor`); with it the swing-foot correction (``T_swing``): an
   unloaded foot follows its planned position relative to the loaded one, measured through
   the pelvis IMU and the nominal FK (:func:`~controller.stabilizer._kernels._swing_correction`), so a tilted
   body does not land it high or late.
8. Optional (``step_adjust``): capture-point step adjustment. In single support the
   swing foot's footprint moves by the DCM error that the stance sole's CoP room cannot
   absorb, grown to the planned touchdown (:mod:`~controller.stabilizer.stepping`, inside
   the kinematic limits); at touchdown the adjusted footprint becomes the foot's shift, so
   the walk continues from where the foot landed. :attr:`Stabilizer.aim` is the footprint
   each foot was last aimed at.
9. Optional (``contact_handover``): support handover on measured contact. The loaded
   flags of steps 3-8 are a foot-load threshold with hysteresis
   (:func:`~controller.stabilizer.contact.in_contact`) instead of ``F_z > f_min``, a swing
   is a foot out of contact rather than a planned swing, and a foot that touches down
   before its planned touchdown is held where it landed
   (:func:`~controller.stabilizer._kernels._hold_early_touchdown`).
10. Optional (``force_difference``): foot-force difference control (Kajita et al. 2010).
    In double support the ZMP target splits the total load between the feet, and the
    difference of the feet's IK-target heights moves so that the measured loads follow
    that split (:func:`~controller.stabilizer._kernels._force_difference`).
11. Joint references out: the walking reference plus the offsets (``dq_ref`` plus the
    ankle/hip offset rates; ``ddq_ref`` unchanged), clipped to the joint limits.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from controller.gait.kinematics import leg_ik
from controller.stabilizer import _kernels as K
from controller.stabilizer.attitude import AttitudeFilter
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.preview import GRAVITY
from controller.stabilizer.reference import WalkingReference
from plant_fmu.kinematics import R_WORLD_FRAME0
from plant_fmu.params import ExoParams

__all__ = ["ANKLE_JOINTS", "ANKLE_SIGN", "HIP_JOINTS", "Stabilizer", "time_to_touchdown"]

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

MAX_IK_DELTA_STEP = 0.6
"""The same bound with step adjustment on (a sideways step of 0.25 m turns the hip roll by
about 0.3 rad) [rad]."""

HIP_JOINTS: tuple[tuple[int, int], tuple[int, int]] = ((4, 5), (7, 6))
"""(pitch, roll) joint numbers of the right and the left hip (Table 1)."""

HIP_SIGN = np.array([-1.0, 1.0])
"""Hip-offset rate sign per stance leg that reduces the pelvis (pitch, roll) tilt (nominal
FK: with the right foot fixed +q4/+q5 pitch/roll the pelvis up, with the left foot fixed
+q7/+q6 pitch/roll it down)."""


class _StateView:
    """A read-only attribute of :class:`Stabilizer` that is a view of the state-vector field
    of the attribute's name (``K.STATE``); ``doc`` is its docstring."""

    def __init__(self, doc: str) -> None:
        self.__doc__ = f"{doc[:-1]} (a view of the state)."
        self._name = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self._name = name

    def __get__(self, obj: Stabilizer | None, objtype: type | None = None
                ) -> NDArray[np.float64]:
        if obj is None:
            return self  # type: ignore[return-value]  # the class attribute: for docs
        return K.STATE.view(obj._st, self._name)

    def __set__(self, obj: Stabilizer, value: object) -> None:
        raise AttributeError(f"{self._name} is read-only (write into the view instead)")


class Stabilizer:
    """ZMP/CoM stabiliser over a :class:`WalkingReference` (see the module docstring).

    The step is one compiled kernel (:func:`controller.stabilizer._kernels.stabilizer_step`)
    on packed arrays laid out by :data:`~controller.stabilizer._kernels.TAB` (the reference),
    :data:`~controller.stabilizer._kernels.CONST` (constants) and
    :data:`~controller.stabilizer._kernels.STATE` (the state); the state attributes below
    are views of that state vector, so a copy of the stabiliser (``copy.deepcopy``, pickle)
    is a complete state.

    Parameters
    ----------
    reference : WalkingReference
    params : ExoParams
        Nominal model (CoM estimate, sole size).
    config : StabilizerConfig
    dt : float
        Sample period [s] (the reference's grid step).
    """

    def __init__(self, reference: WalkingReference, params: ExoParams,
                 config: StabilizerConfig, dt: float) -> None:
        self.ref = reference
        self.params = params
        self.config = config
        self.dt = float(dt)
        est = ComEstimator(params)
        plan = reference.plan
        m = config.cop_margin
        half = np.array([0.0, 0.5 * params.l_1, 0.0])
        ground = np.minimum(plan.ankle_right[:, 2], plan.ankle_left[:, 2]) - params.l_fh
        z_c = float(np.median(reference.com[:, 2] - ground))  # [m]
        self.omega = float(np.sqrt(GRAVITY / z_c))  # LIPM natural frequency [1/s]
        K1 = config.K1 if config.K1 is not None else 1.0 + config.dcm_gain / self.omega
        self.K1 = float(K1)  # [-]
        self.K2 = float(config.K2 if config.K2 is not None else K1 / self.omega)  # [s]
        self._tab = np.zeros((reference.t.size, K.TAB.width))
        stepping = config.step_adjust
        # the leg IK of the unshifted reference, once for all samples (re-anchoring adds
        # the difference to the shifted IK, so planned foot pitch etc. are kept)
        q_ik = leg_ik(params, reference.hip - half, reference.hip + half, plan.ankle_right,
                      plan.ankle_left)
        K.TAB.pack(self._tab, q=reference.q, dq=reference.dq, ddq=reference.ddq,
                   plan_r=plan.ankle_right, plan_l=plan.ankle_left, hip=reference.hip,
                   zmp=reference.zmp, com=reference.com[:, :2], dcom=reference.dcom[:, :2],
                   stance=plan.stance_flags, q_ik=q_ik,
                   t_rem=time_to_touchdown(reference.t, plan.phase), tilt=reference.tilt)
        self._cf = np.zeros(K.CONST.width)
        K.CONST.pack(
            self._cf, f_min=config.f_min, T_vel=config.T_vel, K1=self.K1, K2=self.K2,
            k_ankle=config.k_ankle, T_ankle=config.T_ankle, T_level=config.T_level,
            T_pelvis=config.T_pelvis, max_offset=config.max_ankle_offset,
            T_reanchor=config.T_reanchor,
            max_reanchor=config.max_reanchor + (config.max_step_adjust if stepping else 0.0),
            c_off=0.5 * (params.l_ff - params.l_fb),
            box=(-params.l_fb + m, params.l_ff - m, -0.5 * params.foot_width + m,
                 0.5 * params.foot_width - m),
            dt=self.dt, l2=params.l_2, l3=params.l_3,
            max_ik=MAX_IK_DELTA_STEP if stepping else MAX_IK_DELTA,
            reanchor=float(config.reanchor), stairs=float(plan.config.terrain != "flat"),
            T_swing=config.T_swing, max_swing=config.max_swing_correction,
            T_settle=config.T_settle,
            signs=np.stack([ANKLE_SIGN, np.repeat(LEVEL_SIGN[:, None], 2, axis=1),
                            np.repeat(HIP_SIGN[:, None], 2, axis=1)]),
            half=half, q_lo=params.q_min, q_hi=params.q_max, dh=est.dh, C=est.C,
            R0=R_WORLD_FRAME0, local=est.local, m=est.masses, m_total=est.m_total,
            step_adjust=float(stepping), omega=self.omega, step_gain=config.step_gain,
            step_deadband=config.step_deadband, max_step=config.max_step_adjust,
            step_length=config.step_max_length, step_wmin=config.step_min_width,
            step_wmax=config.step_max_width, step_speed=config.step_speed,
            step_freeze=config.step_freeze, step_reach=config.step_reach,
            contact=float(config.contact_handover), contact_on=config.contact_on,
            contact_off=config.contact_off, force_diff=float(config.force_difference),
            k_force=config.k_force, T_force=config.T_force,
            max_force_z=config.max_force_offset, T_force_lp=config.T_force_filter)
        self._ci = np.zeros(K.ICONST.width, dtype=np.int64)
        K.ICONST.pack(self._ci, frames=est.frames_used,
                      idx=[[[j - 1 for j in pair] for pair in ANKLE_JOINTS],
                           [[j - 1 for j in pair] for pair in HIP_JOINTS]])
        self._st = np.zeros(K.STATE.width)
        self._work = np.zeros((15, 4, 4))
        self._out = np.zeros(K.OUT.width)
        self._attitude = (AttitudeFilter(config.T_attitude, self.dt)
                          if (config.T_attitude or 0.0) > 0.0 else None)
        self.reset()

    def reset(self) -> None:
        """Zero the offsets, shifts and corrections and the CoM-rate filter."""
        self._st[:] = 0.0
        plan = self.ref.plan
        K.STATE.pack(self._st, loaded=1.0, newest=-1.0, R_feet=np.eye(3), contact=1.0,
                     aim=[plan.ankle_right[0, :2], plan.ankle_left[0, :2]])
        self._work[:] = 0.0
        if self._attitude is not None:
            self._attitude.reset()
        K.OUT.pack(self._out, com=self.ref.com[0], zmp_target=self.ref.zmp[0])

    @property
    def table(self) -> NDArray[np.float64]:
        """The packed reference, one row per sample (N, ``TAB.width``) (read-only data,
        shared by copies of a controller state)."""
        return self._tab

    @property
    def constants(self) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
        """The packed float and int constants (``CONST``, ``ICONST``) (read-only data)."""
        return self._cf, self._ci

    # ------------------------------------------------------------------ state (views)
    # each a view of the state field of its own name
    offset = _StateView("Ankle offsets [foot, (pitch, roll)] (2, 2) [rad].")
    hip_offset = _StateView("Hip offsets [leg, (pitch, roll)] (2, 2) [rad].")
    foot_shift = _StateView("Re-anchored footprint shifts [foot, (x, y)] (2, 2) [m].")
    hip_shift = _StateView("Hip shift following the re-anchored feet (2,) [m].")
    swing_corr = _StateView("Swing-foot IK-target corrections [foot, (x, y, z)] (2, 3) [m].")
    ik_delta = _StateView("Last re-anchoring correction of the joint reference (10,) [rad].")
    dcom = _StateView("Low-passed CoM rate estimate (3,) [m/s].")
    feet_vector = _StateView("Left minus right ankle from the last CoM estimate, world axes "
                             "(3,) [m].")
    adjust = _StateView("Step adjustment of the swing foot's footprint [foot, (x, y)] (2, 2) "
                        "[m].")
    aim = _StateView("Footprint each foot was last aimed at while unloaded (planned footprint "
                     "plus shift plus adjustment) [foot, (x, y)] (2, 2) [m].")
    dz_force = _StateView("Force-difference control's IK-target height difference, left minus "
                          "right (() array) [m].")
    f_lp = _StateView("Low-passed foot loads the force-difference control reads (2,) [N].")
    R_feet = _StateView("World rotations of the right and left foot from the last estimate "
                        "(2, 3, 3).")

    def _state(self, name: str) -> NDArray[np.float64]:
        return K.STATE.view(self._st, name)

    @property
    def loaded(self) -> NDArray[np.bool_]:
        """Feet (right, left) loaded above ``f_min`` at the last re-anchoring (a copy)."""
        return self._state("loaded") != 0.0

    @property
    def contact(self) -> NDArray[np.bool_]:
        """Feet (right, left) in measured contact (``contact_handover``'s hysteresis state;
        both ``True`` with it off) (a copy)."""
        return self._state("contact") != 0.0

    @property
    def newest(self) -> int:
        """Foot (0 right, 1 left) that touched down last; -1 before any touchdown."""
        return int(self._state("newest"))

    @property
    def com(self) -> NDArray[np.float64]:
        """CoM estimate of the last step (3,) [m] (a copy)."""
        return K.OUT.view(self._out, "com").copy()

    @property
    def zmp_target(self) -> NDArray[np.float64]:
        """ZMP target of the last step (2,) [m] (a copy)."""
        return K.OUT.view(self._out, "zmp_target").copy()

    # ------------------------------------------------------------------ step
    def step(self, k: int, q: NDArray[np.float64], pelvis_rpy: NDArray[np.float64],
             F_z: tuple[float, float], cop: tuple[NDArray[np.float64], NDArray[np.float64]],
             pelvis_omega: NDArray[np.float64] | None = None
             ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Joint references for sample ``k`` (the state is updated in place).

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
        pelvis_omega : (3,) ndarray [rad/s], optional
            Measured pelvis angular velocity, world frame (the IMU rate), for the attitude
            filter (``T_attitude``); without it the attitude reading is used as it comes.

        Returns
        -------
        q_ref, dq_ref, ddq_ref : (10,) ndarray [rad], [rad/s], [rad/s²]
        """
        k = min(max(int(k), 0), self._tab.shape[0] - 1)
        if not self.config.enabled:
            row = self._tab[k]
            return (K.TAB.view(row, "q").copy(), K.TAB.view(row, "dq").copy(),
                    K.TAB.view(row, "ddq").copy())
        out = self._out
        rpy = _f64(pelvis_rpy)
        if self._attitude is not None and pelvis_omega is not None:
            rpy = self._attitude.step(rpy, _f64(pelvis_omega))
        K.stabilizer_step(k, _f64(q), rpy, float(F_z[0]), float(F_z[1]),
                          _f64(cop[0]), _f64(cop[1]), self._tab, self._cf, self._ci,
                          self._st, self._work, out)
        return (K.OUT.view(out, "q_ref").copy(), K.OUT.view(out, "dq_ref").copy(),
                K.OUT.view(out, "ddq_ref").copy())


def time_to_touchdown(t: NDArray[np.float64], phase: NDArray[np.int64]
                      ) -> NDArray[np.float64]:
    """Per sample the time left in its single support [s]: from ``t[k]`` to the first
    sample of the next phase (the planned touchdown; the last sample when the plan ends in
    single support); 0 in double support.

    ``t`` (N,) [s], ``phase`` (N,) as :attr:`controller.gait.planner.GaitPlan.phase`.
    """
    out = np.zeros(t.size)
    edges = np.flatnonzero(np.diff(phase)) + 1
    starts = np.concatenate(([0], edges))
    ends = np.concatenate((edges, [t.size - 1]))
    for a, b in zip(starts, ends):
        if phase[a] != 0:
            out[a:b] = t[b] - t[a:b]
    return out


def _f64(a: object) -> NDArray[np.float64]:
    """``a`` as a float64 array (no copy when it already is one)."""
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a
    return np.asarray(a, dtype=np.float64)

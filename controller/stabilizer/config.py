"""Configuration of the ZMP/CoM stability compensation (frozen, keyword-only, validated)."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from confcheck import ConfigError
from confcheck.checks import boolean, from_table, integer, number

__all__ = ["ATTITUDE_DEFAULTS", "StabilizerConfig"]

_SWITCHES = ("enabled", "replan_com", "replan_com_stairs", "reanchor", "step_adjust",
             "contact_handover", "force_difference")
_POSITIVE = ("preview_horizon", "T_ankle", "T_vel", "max_ankle_offset", "T_reanchor",
             "max_reanchor", "max_swing_correction", "max_step_adjust", "step_max_length",
             "step_max_width", "step_speed", "step_reach", "T_force", "max_force_offset")
_NON_NEGATIVE = ("K1", "K2", "dcm_gain", "k_ankle", "cop_margin", "f_min", "T_level",
                 "T_pelvis", "T_swing", "T_settle", "landing_depth", "T_landing",
                 "step_gain", "step_deadband", "step_min_width", "step_freeze",
                 "contact_on", "contact_off", "k_force", "T_attitude", "T_force_filter")
_OPTIONAL = ("K1", "K2", "T_attitude")

ATTITUDE_DEFAULTS: dict[str, float] = {"ideal": 0.0, "harmonic-drive": 0.5}
"""``T_attitude`` [s] per actuator preset of the plant when the scenario does not set it: an
ideal plant's attitude reading is exact (a filter could only add its integration error,
measured up to 6e-5 rad on the default walk); a hardware-like IMU's is noisy (the
harmonic-drive preset's 0.5° white noise, docs/plant.md)."""


@dataclass(frozen=True, kw_only=True)
class StabilizerConfig:
    """Parameters of the stabiliser (feed-forward reference + feedback), SI units.

    Parameters
    ----------
    enabled : bool
        ``False``: the joint references pass through unchanged (pure joint tracking).
    replan_com : bool
        ``True``: replace the plan's hip path by the preview-control one (see
        :mod:`controller.stabilizer.reference`); ``False``: keep the planner's hip path.
    replan_com_stairs : bool
        Replan the hip path as with ``replan_com`` on any terrain but flat ground, whatever
        ``replan_com`` says. On stairs the planner's hip path leaves its ZMP behind the heels
        when the walk settles on the top tread (0.18 m rise: margin -0.012 m), and a body
        that tracks it tips backwards.
    preview_horizon : float
        Preview-control horizon of the CoM path [s].
    zmp_inset_y : float
        Lateral shift of the single-support ZMP reference from the sole centre towards the
        body's midline [m].
    com_iterations : int
        Fixed-point iterations matching the multi-mass CoM to the preview CoM [-].
    K1 : float or None
        ZMP target shift per metre of CoM error, p = p_ref + K1 (c - c_ref) + … [-];
        ``None``: derived from ``dcm_gain`` (``1 + dcm_gain / ω``).
    K2 : float or None
        ZMP target shift per m/s of CoM velocity error [s]; ``None``: ``K1 / ω``.
    dcm_gain : float
        Convergence rate ``k`` of the divergent component of motion ξ = c + ċ/ω (Englsberger
        2015) when ``K1``/``K2`` are not given: p = p_ref + (1 + k/ω)(ξ - ξ_ref), so that
        ξ - ξ_ref decays as exp(-k t); ω = sqrt(g / z_c) from the reference's CoM height
        [1/s]. ``K1 = 1`` (k = 0) leaves the DCM error undamped.
    k_ankle : float
        Ankle admittance gain: angle rate per N·m of CoP torque error [rad/(s·N·m)].
    T_ankle : float
        Time constant with which the ankle offsets return to zero [s].
    max_ankle_offset : float
        Bound on each ankle reference offset [rad].
    cop_margin : float
        The CoP target is kept this far inside the sole [m].
    T_level : float
        Time constant with which an unloaded (swing) foot's ankle offsets level its sole,
        from the measured pelvis attitude and joint angles [s]; 0 disables levelling (the
        offsets then relax with ``T_ankle``).
    T_pelvis : float
        Time constant of the pelvis levelling through the stance hips [s]; 0 disables it.
    landing_depth : float
        The landing foot's reference goes this far below the ground around touchdown and
        through the following double support, so that it takes the load [m].
    T_landing : float
        Duration of the ramps into and out of the landing depth [s].
    reanchor : bool
        Move the footprints (and the hip) to where the feet actually landed, measured by
        the nominal FK; keeps double support free of internal forces from landing errors.
    T_reanchor : float
        Time constant with which a swinging foot's shift follows the stance foot's [s].
    max_reanchor : float
        Bound on each footprint shift per axis [m].
    T_settle : float
        In double support the footprint of the foot that touched down last keeps following
        the measured foot-to-foot vector with this time constant [s]; 0 disables it.
    T_swing : float
        Time constant of the swing-foot correction [s]: while one foot is loaded and the
        other not, the unloaded foot's IK target is moved so that, with the measured pelvis
        roll/pitch and joint angles (nominal FK from the loaded foot), it follows its planned
        position relative to the loaded foot (height and landing point corrected for body
        tilt and pelvis error); 0 disables it. After touchdown the correction fades with
        ``T_reanchor``.
    max_swing_correction : float
        Bound on each axis of the swing-foot correction [m].
    f_min : float
        Vertical foot force below which a foot is not regulated [N].
    T_vel : float
        Time constant of the low-pass filter on the estimated CoM velocity [s].
    step_adjust : bool
        Capture-point step adjustment (:mod:`controller.stabilizer.stepping`): in single
        support the swing foot's footprint moves by the DCM error the stance sole cannot
        absorb, grown to the planned touchdown, ``step_gain · dz(e) · exp(ω T_rem)``; at
        touchdown the footprint is where the foot landed (re-anchoring), so the rest of the
        walk goes on from there. Needs ``reanchor``.
    step_gain : float
        ``k_step``, the fraction of the predicted excess DCM error stepped over [-].
    step_deadband : float
        DCM error beyond the sole's CoP room that is left to the ankles [m].
    max_step_adjust : float
        Bound on each axis of one footstep's adjustment [m]; the re-anchored footprint
        shifts are then bounded by ``max_reanchor + max_step_adjust``.
    step_max_length : float
        Largest distance along x between the aimed swing ankle and the stance ankle [m].
    step_min_width, step_max_width : float
        Smallest and largest lateral distance between the aimed swing ankle and the stance
        ankle, on the swing foot's side (no crossing) [m].
    step_speed : float
        Fastest change of the adjustment [m/s]; its joint-space rate is added to
        ``dq_ref`` (the laws track rates).
    step_reach : float
        The adjustment moves so as to reach its target within this time, or ``step_freeze``
        before the planned touchdown if that is sooner [s].
    step_freeze : float
        The aim is held over the last ``step_freeze`` of a planned swing [s].
    contact_handover : bool
        Hand support over on measured contact instead of the planned stance: a foot is in
        contact once its measured load ``F_z`` rises above ``contact_on`` and until it falls
        below ``contact_off`` (hysteresis). Which foot is support, the ankle admittance, the
        re-anchoring (touchdown, a swinging foot's relaxation), the swing-foot correction and
        step adjustment's single-support window then follow that contact state; a foot in
        contact during its planned swing (an early touchdown) is held where it landed (its
        remaining planned motion is cancelled in its footprint shift and, for height, in its
        swing correction, which then fades with ``T_reanchor``). Off: the loads are compared
        with ``f_min`` and the planned stance bounds the swing, as before.
    contact_on : float
        Load above which a foot enters contact [N] (40 N: about 5 % of the default
        wearer's and exoskeleton's weight; the best of the thresholds measured on the
        pushed capture-step walk, docs/walking.md).
    contact_off : float
        Load below which a foot in contact leaves it [N]; below ``contact_on``.
    force_difference : bool
        Foot-force difference control (Kajita et al. 2010, IROS, "Biped walking
        stabilization based on linear inverted pendulum tracking"): while both feet are
        loaded, the ZMP target splits the total load between them (the right foot's share
        falls linearly from 1 at its sole centre to 0 at the left's), and the difference
        of the feet's IK-target heights ``Δz`` (left minus right) moves so that the measured
        load difference follows that split:
        ``dΔz/dt = -k_force ((F_l* - F_r*) - (F_l - F_r)) - Δz / T_force``, half of it on
        each foot. A landing foot then takes the load as the ZMP target hands it over,
        instead of all at once through the stiff legs, and the foot that leaves it unloads
        before it lifts. Outside double support ``Δz`` decays with ``T_force``.
    k_force : float
        Gain of the height difference per newton of load-difference error [m/(N·s)]
        (3e-4: of 1e-4, 3e-4 and 1e-3 the smallest that removed the closing step's
        unplanned lift from the ideal TDE-iPIDESMC default walk, docs/walking.md).
    T_force : float
        Time constant with which the height difference returns to zero [s].
    max_force_offset : float
        Bound on the height difference ``|Δz|`` [m].
    T_force_filter : float
        Time constant of the low-pass filter on the foot loads that the force-difference
        control reads [s]; 0: unfiltered.
    T_attitude : float or None
        Time constant of the pelvis-attitude complementary filter [s]
        (:mod:`controller.stabilizer.attitude`): the attitude the stabiliser uses follows
        the integrated IMU rate (``pelvis_omega``) and is pulled towards the measured
        attitude with this time constant, so attitude noise is averaged over about
        ``T_attitude`` without the lag of a low-pass filter; 0: the measured attitude as it
        comes (so also without a rate input). ``None``: the plant preset's default,
        :data:`ATTITUDE_DEFAULTS` (:meth:`for_actuators`; 0 where nothing resolves it).
    """

    enabled: bool = True
    replan_com: bool = False
    replan_com_stairs: bool = True
    preview_horizon: float = 1.6  # [s]
    zmp_inset_y: float = 0.0  # [m]
    com_iterations: int = 3
    K1: float | None = None  # [-]
    K2: float | None = None  # [s]
    dcm_gain: float = 3.0  # [1/s]
    k_ankle: float = 0.005  # [rad/(s·N·m)]
    T_ankle: float = 0.3  # [s]
    max_ankle_offset: float = 0.25  # [rad]
    cop_margin: float = 0.02  # [m]
    T_level: float = 0.05  # [s]
    T_pelvis: float = 0.0  # [s]
    landing_depth: float = 0.0  # [m]
    T_landing: float = 0.05  # [s]
    reanchor: bool = True
    T_reanchor: float = 0.2  # [s]
    max_reanchor: float = 0.15  # [m]
    T_settle: float = 0.05  # [s]
    T_swing: float = 0.02  # [s]
    max_swing_correction: float = 0.08  # [m]
    f_min: float = 50.0  # [N]
    T_vel: float = 0.02  # [s]
    step_adjust: bool = False
    step_gain: float = 1.0  # [-]
    step_deadband: float = 0.01  # [m]
    max_step_adjust: float = 0.25  # [m]
    step_max_length: float = 0.5  # [m]
    step_min_width: float = 0.15  # [m]
    step_max_width: float = 0.45  # [m]
    step_speed: float = 1.5  # [m/s]
    step_reach: float = 0.2  # [s]
    step_freeze: float = 0.05  # [s]
    contact_handover: bool = False
    contact_on: float = 40.0  # [N]
    contact_off: float = 20.0  # [N]
    force_difference: bool = False
    k_force: float = 3e-4  # [m/(N·s)]
    T_force: float = 0.1  # [s]
    max_force_offset: float = 0.02  # [m]
    T_force_filter: float = 0.0  # [s]
    T_attitude: float | None = None  # [s] (None: ATTITUDE_DEFAULTS of the plant's preset)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            key, v = f"stabilizer.{f.name}", getattr(self, f.name)
            if f.name in _SWITCHES:
                boolean(key, v)
            elif f.name == "com_iterations":
                object.__setattr__(self, f.name, integer(key, v, lower=0))
            else:
                bounded = f.name in _POSITIVE or f.name in _NON_NEGATIVE
                object.__setattr__(self, f.name, number(key, v, lower=0.0 if bounded else None,
                                                        strict=f.name in _POSITIVE,
                                                        allow_none=f.name in _OPTIONAL))
        if self.step_adjust and not self.reanchor:
            raise ConfigError("stabilizer.step_adjust", "needs stabilizer.reanchor = true "
                              "(the adjusted footprint is kept by re-anchoring)")
        if self.contact_off >= self.contact_on:
            raise ConfigError("stabilizer.contact_off", f"must be below contact_on "
                              f"({self.contact_off} >= {self.contact_on})")
        if self.step_min_width >= self.step_max_width:
            raise ConfigError("stabilizer.step_min_width", f"must be below step_max_width "
                              f"({self.step_min_width} >= {self.step_max_width})")

    def for_actuators(self, actuators: str) -> StabilizerConfig:
        """This configuration with ``T_attitude = None`` resolved for a plant on actuator
        preset ``actuators`` (:data:`ATTITUDE_DEFAULTS`; 0 for a preset not listed)."""
        if self.T_attitude is not None:
            return self
        return dataclasses.replace(self, T_attitude=ATTITUDE_DEFAULTS.get(actuators, 0.0))

    @classmethod
    def from_mapping(cls, mapping: Mapping[str, Any]) -> StabilizerConfig:
        """Build from a TOML table; unknown keys raise :class:`ConfigError` naming them."""
        return from_table(cls, mapping, "stabilizer", escape=True)

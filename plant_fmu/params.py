"""One source of truth for the exoskeleton's physical parameters (paper §2).

Every number that describes the exoskeleton + wearer lives here: the DART builder, the
FMU parameters, the kinematics and the gait planner all read :class:`ExoParams`.
Human segments follow Winter's anthropometric fractions of body mass ``M`` and height
``H`` (``shared/REFERENCES.md`` §1); the exoskeleton frame adds its own link masses, and a
payload sits on the pelvis.

Geometry conventions (all SI: m, kg, kg·m², rad, N·m)
-----------------------------------------------------
World: x forward, y left, z up. At the zero posture every body frame is aligned with the
world axes and both legs hang straight down.

Body frames (origins) used by the DART builder and by the multi-mass ZMP:

- ``pelvis``: midpoint between the two hip joints. The HAT mass (head-arms-trunk), the
  pelvis frame mass and the payload sit above it.
- ``thigh``: hip joint centre; the thigh extends to ``(0, 0, -l_2)`` (the knee).
- ``shank``: knee; extends to ``(0, 0, -l_3)`` (the ankle).
- ``foot``: ankle joint centre; the rigid flat sole is at ``z = -l_fh``, from
  ``x = -l_fb`` (heel) to ``x = +l_ff`` (toe), ``foot_width`` wide.

Joint numbering is the paper's Table 1: 1 right ankle roll, 2 right ankle pitch, 3 right
knee, 4 right hip pitch, 5 right hip roll, 6 left hip roll, 7 left hip pitch, 8 left knee,
9 left ankle pitch, 10 left ankle roll. Joint angles use the D-H sign convention of
:mod:`plant_fmu.kinematics` (the chain runs from the right foot up to the pelvis and down to
the left foot): right-knee flexion is negative, left-knee flexion positive; with a level
pelvis and flat feet ``q4 = -q2 - q3``, ``q5 = -q1``, ``q9 = -q7 - q8``, ``q10 = -q6``
(Eq. 2).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from plant_fmu.errors import ParameterError

__all__ = [
    "JOINT_NAMES",
    "N_JOINTS",
    "STAIR_START",
    "ExoParams",
    "Segment",
]

N_JOINTS = 10
"""Number of actuated joints (paper Table 1)."""

STAIR_START = 0.80  # [m]
"""Default x of the first stair's front edge (the plant's terrain and the gait planner)."""

JOINT_NAMES: tuple[str, ...] = (
    "right_ankle_roll",
    "right_ankle_pitch",
    "right_knee",
    "right_hip_pitch",
    "right_hip_roll",
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "left_ankle_roll",
)
"""Joint names, index ``i-1`` for the paper's joint ``i``."""

# Winter, Table 4.1: (mass / M, length / H, CoM from proximal / length, r_gyr / length)
_THIGH = (0.100, 0.245, 0.433, 0.323)
_SHANK = (0.0465, 0.246, 0.433, 0.302)
_FOOT_MASS = 0.0145
_FOOT_RGYR = 0.475
_ANKLE_HEIGHT = 0.039  # of H
_HAT = (0.678, 0.288, 0.626, 0.496)

_DEFAULT_ARMATURE = (0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1)  # [kg·m²]
_DEFAULT_Q_MIN = (-0.5, -0.8, -2.1, -1.6, -0.6, -0.6, -1.6, -0.05, -0.8, -0.5)  # [rad]
_DEFAULT_Q_MAX = (0.5, 0.8, 0.05, 1.6, 0.6, 0.6, 1.6, 2.1, 0.8, 0.5)  # [rad]
_DEFAULT_TAU_MAX = (150.0, 200.0, 250.0, 250.0, 200.0,
                    200.0, 250.0, 250.0, 200.0, 150.0)  # [N·m]
_DEFAULT_Q0 = (0.0, 0.15, -0.3, 0.15, 0.0, 0.0, -0.15, 0.3, -0.15, 0.0)  # [rad]


@dataclass(frozen=True)
class Segment:
    """A rigid segment's inertial data in its body frame (see module docstring).

    Attributes
    ----------
    name : str
        Body name (``pelvis``, ``right_thigh`` …).
    mass : float
        Mass [kg] (human segment + exoskeleton frame link, + payload for the pelvis).
    com : tuple of 3 float
        Centre of mass in the body frame [m].
    inertia : tuple of 3 float
        Principal moments of inertia about the CoM, body axes x, y, z [kg·m²].
    """

    name: str
    mass: float
    com: tuple[float, float, float]
    inertia: tuple[float, float, float]


def _tuple10(name: str, value: object) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in value)  # type: ignore[union-attr]
    except TypeError as exc:
        raise ParameterError(name, value, "must be a sequence of 10 numbers") from exc
    if len(out) != N_JOINTS:
        raise ParameterError(name, value, f"must have {N_JOINTS} entries, has {len(out)}")
    return out


@dataclass(frozen=True, kw_only=True)
class ExoParams:
    """Physical parameters of exoskeleton + wearer (frozen, validated on construction).

    Parameters
    ----------
    body_mass : float
        Wearer's body mass M [kg].
    body_height : float
        Wearer's height H [m].
    payload_mass : float
        Payload carried on the pelvis [kg].
    frame_pelvis_mass, frame_thigh_mass, frame_shank_mass, frame_foot_mass : float
        Exoskeleton frame link masses [kg] (per side for the leg links), placed at the
        human segment's CoM.
    hip_width : float
        Distance between the hip joints, ``l_1`` [m]; the ankles are planned at ``±l_1/2``.
    l_ff, l_fb : float
        Sole length in front of / behind the ankle [m].
    foot_width : float
        Foot-plate width [m].
    armature : 10 floats
        Actuator reflected inertia per joint (rotor inertia × gear ratio²) [kg·m²].
    q_min, q_max : 10 floats
        Joint position limits [rad] (D-H sign convention).
    tau_max : 10 floats
        Joint torque limits (symmetric) [N·m].
    q0 : 10 floats
        Default initial posture [rad].
    friction : float
        Foot-ground Coulomb friction coefficient [-].
    """

    body_mass: float = 70.0  # [kg]
    body_height: float = 1.75  # [m]
    payload_mass: float = 0.0  # [kg]
    frame_pelvis_mass: float = 6.0  # [kg]
    frame_thigh_mass: float = 2.5  # [kg] each side
    frame_shank_mass: float = 2.0  # [kg] each side
    frame_foot_mass: float = 1.0  # [kg] each side
    hip_width: float = 0.22  # [m] l_1
    l_ff: float = 0.17  # [m]
    l_fb: float = 0.07  # [m]
    foot_width: float = 0.14  # [m]
    armature: tuple[float, ...] = field(default=_DEFAULT_ARMATURE)  # [kg·m²]
    q_min: tuple[float, ...] = field(default=_DEFAULT_Q_MIN)  # [rad]
    q_max: tuple[float, ...] = field(default=_DEFAULT_Q_MAX)  # [rad]
    tau_max: tuple[float, ...] = field(default=_DEFAULT_TAU_MAX)  # [N·m]
    q0: tuple[float, ...] = field(default=_DEFAULT_Q0)  # [rad]
    friction: float = 1.0  # [-]

    def __post_init__(self) -> None:
        for name in ("armature", "q_min", "q_max", "tau_max", "q0"):
            object.__setattr__(self, name, _tuple10(name, getattr(self, name)))
        positive = ("body_mass", "body_height", "hip_width", "l_ff", "l_fb", "foot_width",
                    "friction")
        non_negative = ("payload_mass", "frame_pelvis_mass", "frame_thigh_mass",
                        "frame_shank_mass", "frame_foot_mass")
        for name in positive + non_negative:
            value = getattr(self, name)
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise ParameterError(name, value, "must be a number")
            if not math.isfinite(value):
                raise ParameterError(name, value, "must be finite")
            if name in positive and value <= 0.0:
                raise ParameterError(name, value, "must be > 0")
            if name in non_negative and value < 0.0:
                raise ParameterError(name, value, "must be >= 0")
        for i in range(N_JOINTS):
            j = i + 1
            if not all(math.isfinite(getattr(self, n)[i])
                       for n in ("armature", "q_min", "q_max", "tau_max", "q0")):
                raise ParameterError(f"joint {j}", None, "limits, armature and q0 must be finite")
            if self.armature[i] < 0.0:
                raise ParameterError(f"armature[{j}]", self.armature[i], "must be >= 0")
            if self.tau_max[i] <= 0.0:
                raise ParameterError(f"tau_max[{j}]", self.tau_max[i], "must be > 0")
            if self.q_min[i] >= self.q_max[i]:
                raise ParameterError(f"q_min[{j}]", self.q_min[i],
                                     f"must be < q_max[{j}] = {self.q_max[i]}")
            if not self.q_min[i] <= self.q0[i] <= self.q_max[i]:
                raise ParameterError(f"q0[{j}]", self.q0[i],
                                     f"outside [{self.q_min[i]}, {self.q_max[i]}]")

    def replace(self, **changes: object) -> ExoParams:
        """Return a copy with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)

    # ------------------------------------------------------------------ lengths [m]
    @property
    def l_1(self) -> float:
        """Hip width, D-H ``a_5`` [m]."""
        return self.hip_width

    @property
    def l_2(self) -> float:
        """Thigh length hip→knee, D-H ``a_3`` and ``a_7`` [m] (0.245 H)."""
        return _THIGH[1] * self.body_height

    @property
    def l_3(self) -> float:
        """Shank length knee→ankle, D-H ``a_2`` and ``a_8`` [m] (0.246 H)."""
        return _SHANK[1] * self.body_height

    @property
    def l_fh(self) -> float:
        """Ankle height above the sole [m] (0.039 H)."""
        return _ANKLE_HEIGHT * self.body_height

    @property
    def foot_length(self) -> float:
        """Sole length ``l_ff + l_fb`` [m]."""
        return self.l_ff + self.l_fb

    @property
    def hip_height_straight(self) -> float:
        """Hip height above the ground with straight legs [m] (0.530 H)."""
        return self.l_fh + self.l_2 + self.l_3

    # ------------------------------------------------------------------ masses [kg]
    @property
    def hat_mass(self) -> float:
        """Human head-arms-trunk mass [kg] (0.678 M)."""
        return _HAT[0] * self.body_mass

    @property
    def pelvis(self) -> Segment:
        """Pelvis body: HAT + pelvis frame + payload, CoM above the hip midpoint."""
        m_hat = self.hat_mass
        z_hat = _HAT[2] * _HAT[1] * self.body_height  # CoM above the hips [m]
        m = m_hat + self.frame_pelvis_mass + self.payload_mass
        # frame mass sits at the hips, HAT and payload at the HAT CoM
        z = (m_hat + self.payload_mass) * z_hat / m
        r = _HAT[3] * _HAT[1] * self.body_height
        i_hat = m_hat * r * r
        # parallel-axis terms for the two point-like masses about the combined CoM
        i_par = (m_hat + self.payload_mass) * (z_hat - z) ** 2 + self.frame_pelvis_mass * z * z
        i_xy = i_hat + i_par
        i_z = 0.3 * i_hat + 0.05 * (self.frame_pelvis_mass + self.payload_mass)
        return Segment("pelvis", m, (0.0, 0.0, z), (i_xy, i_xy, i_z))

    def thigh(self, side: str) -> Segment:
        """Thigh body of ``side`` (``"right"``/``"left"``), origin at the hip."""
        return self._limb(f"{side}_thigh", _THIGH, self.l_2, self.frame_thigh_mass)

    def shank(self, side: str) -> Segment:
        """Shank body of ``side``, origin at the knee."""
        return self._limb(f"{side}_shank", _SHANK, self.l_3, self.frame_shank_mass)

    def foot(self, side: str) -> Segment:
        """Foot body of ``side``, origin at the ankle, CoM at the sole plate's centre."""
        m = _FOOT_MASS * self.body_mass + self.frame_foot_mass
        com = ((self.l_ff - self.l_fb) / 2.0, 0.0, -self.l_fh / 2.0)
        L, W, Hh = self.foot_length, self.foot_width, self.l_fh
        # solid box of the sole plate's size
        inertia = (m * (W * W + Hh * Hh) / 12.0, m * (L * L + Hh * Hh) / 12.0,
                   m * (L * L + W * W) / 12.0)
        return Segment(f"{side}_foot", m, com, inertia)

    def _limb(self, name: str, frac: tuple[float, float, float, float], length: float,
              frame_mass: float) -> Segment:
        m = frac[0] * self.body_mass + frame_mass
        r = frac[3] * length
        i_t = m * r * r
        i_axial = 0.1 * i_t
        return Segment(name, m, (0.0, 0.0, -frac[2] * length), (i_t, i_t, i_axial))

    def segments(self) -> tuple[Segment, ...]:
        """The seven massive segments: pelvis, then right and left thigh, shank, foot."""
        out = [self.pelvis]
        for side in ("right", "left"):
            out += [self.thigh(side), self.shank(side), self.foot(side)]
        return tuple(out)

    @property
    def total_mass(self) -> float:
        """Total mass of exoskeleton + wearer + payload [kg]."""
        return sum(s.mass for s in self.segments())

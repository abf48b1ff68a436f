"""Actuator and sensor parameters of the exoskeleton's joints, and the named presets.

A real exoskeleton joint is not an ideal torque source with exact sensing: a motor behind a
gearbox (reflected rotor inertia, friction), a current loop that lags, a field bus that
delays the command, a torque that falls with speed, encoders that quantise the angle and
an IMU and foot sensors with noise. :class:`ActuatorParams` holds those figures (SI units);
:mod:`plant_fmu.drive` runs them inside the plant's DART steps. The reflected rotor inertia
itself is :attr:`plant_fmu.params.ExoParams.armature` (kept there: it is part of the rigid
body model, see :mod:`plant_fmu.model`).

All-zero figures are the *ideal* joint (today's plant, bit for bit): no friction, no lag,
no delay, no torque–speed limit (``no_load_speed`` 0 means none), exact angles
(``encoder_bits`` 0 means no encoder model: exact angle, velocity and acceleration), no
noise.

Presets (:data:`PRESETS`) map FMU parameter names to values; ``[plant] actuators`` of a
scenario picks one and ``[plant] parameters`` overrides single values. The sources of the
``harmonic-drive`` figures are in docs/plant.md ("Actuator presets").
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from plant_fmu.errors import ParameterError
from plant_fmu.params import N_JOINTS

__all__ = ["ACTUATOR_PRESETS", "PRESETS", "ActuatorParams", "preset_parameters"]

_ZERO10 = (0.0,) * N_JOINTS
_ANKLE_OR_HIP_ROLL = (0, 1, 4, 5, 8, 9)  # joints 1, 2, 5, 6, 9, 10 (index)


def _reals(name: str, value: object, *, n: int = N_JOINTS) -> tuple[float, ...]:
    try:
        out = tuple(float(v) for v in value)  # type: ignore[union-attr]
    except (TypeError, ValueError) as exc:
        raise ParameterError(name, value, f"must be a sequence of {n} numbers") from exc
    if len(out) != n:
        raise ParameterError(name, value, f"must have {n} entries, has {len(out)}")
    for k, v in enumerate(out, start=1):
        if not (math.isfinite(v) and v >= 0.0):
            raise ParameterError(f"{name}[{k}]", v, "must be finite and >= 0")
    return out


def _nonneg(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(name, value, "must be a number")
    v = float(value)
    if not (math.isfinite(v) and v >= 0.0):
        raise ParameterError(name, value, "must be finite and >= 0")
    return v


@dataclass(frozen=True, kw_only=True)
class ActuatorParams:
    """Actuator and sensor figures of the 10 joints (frozen, validated; SI units).

    Parameters
    ----------
    joint_damping : 10 floats
        Viscous joint friction [N·m·s/rad] (DART's implicit joint damping).
    coulomb_friction : 10 floats
        Coulomb joint friction [N·m]: a joint at rest stays at rest while the rest of its
        torque is below this (DART's joint Coulomb-friction constraint).
    torque_time_constant : float
        First-order lag from the (delayed) torque command to the joint torque [s]; 0: none.
    actuation_delay : float
        Delay of the torque command [s], a whole number of DART steps; 0: none.
    no_load_speed : 10 floats
        Joint speed at which the available torque falls to 0 [rad/s] (the DC-motor line
        ``tau_max (±1 - dq/no_load_speed)``, capped at ``±tau_max``); 0: no limit.
    encoder_bits : 10 ints
        Encoder resolution per joint [bit] over 2π; the measured angle is quantised to
        ``2π/2**bits`` and the measured velocity and acceleration are its differences over
        each DART step. 0: exact angle, velocity and acceleration.
    imu_noise : float
        Standard deviation of white noise on the measured pelvis attitude [rad].
    imu_rate_noise : float
        Standard deviation of white noise on the measured pelvis angular rate [rad/s].
    force_sensor_noise : float
        Standard deviation of the measured vertical load of each foot [N]. Each sole
        carries four load cells at its corners, each with noise ``force_sensor_noise/2``;
        the measured load is their sum and the measured CoP their weighted mean.
    noise_seed : int
        Seed of the noise generator (the same seed gives the same noise).
    """

    joint_damping: tuple[float, ...] = field(default=_ZERO10)  # [N·m·s/rad]
    coulomb_friction: tuple[float, ...] = field(default=_ZERO10)  # [N·m]
    torque_time_constant: float = 0.0  # [s]
    actuation_delay: float = 0.0  # [s]
    no_load_speed: tuple[float, ...] = field(default=_ZERO10)  # [rad/s]
    encoder_bits: tuple[int, ...] = field(default=(0,) * N_JOINTS)  # [bit]
    imu_noise: float = 0.0  # [rad]
    imu_rate_noise: float = 0.0  # [rad/s]
    force_sensor_noise: float = 0.0  # [N]
    noise_seed: int = 0

    def __post_init__(self) -> None:
        for name in ("joint_damping", "coulomb_friction", "no_load_speed"):
            object.__setattr__(self, name, _reals(name, getattr(self, name)))
        for name in ("torque_time_constant", "actuation_delay", "force_sensor_noise",
                     "imu_noise", "imu_rate_noise"):
            object.__setattr__(self, name, _nonneg(name, getattr(self, name)))
        bits = tuple(self.encoder_bits) if not isinstance(self.encoder_bits, str) else ()
        if len(bits) != N_JOINTS:
            raise ParameterError("encoder_bits", self.encoder_bits,
                                 f"must have {N_JOINTS} entries")
        for k, b in enumerate(bits, start=1):
            if isinstance(b, bool) or not float(b).is_integer() or not 0 <= b <= 32:
                raise ParameterError(f"encoder_bits[{k}]", b, "must be a whole number in "
                                                              "[0, 32] (0: exact)")
        object.__setattr__(self, "encoder_bits", tuple(int(b) for b in bits))
        seed = self.noise_seed
        if isinstance(seed, bool) or not float(seed).is_integer() or seed < 0:
            raise ParameterError("noise_seed", seed, "must be a whole number >= 0")
        object.__setattr__(self, "noise_seed", int(seed))

    @property
    def ideal(self) -> bool:
        """True when every figure is the ideal joint's (the plant then runs as before)."""
        return (not any(self.joint_damping) and not any(self.coulomb_friction)
                and self.torque_time_constant == 0.0 and self.actuation_delay == 0.0
                and not any(self.no_load_speed) and not any(self.encoder_bits)
                and self.imu_noise == 0.0 and self.imu_rate_noise == 0.0
                and self.force_sensor_noise == 0.0)

    @property
    def drive_ideal(self) -> bool:
        """True when the command path (delay, lag, torque–speed line) is ideal."""
        return (self.torque_time_constant == 0.0 and self.actuation_delay == 0.0
                and not any(self.no_load_speed))

    def replace(self, **changes: object) -> ActuatorParams:
        """A copy with ``changes`` applied (validated again)."""
        return dataclasses.replace(self, **changes)  # type: ignore[arg-type]

    @classmethod
    def from_parameters(cls, values: Mapping[str, Any]) -> ActuatorParams:
        """Build from FMU parameter values by FMI name (``joint_damping[1]`` …); missing
        names keep the ideal value."""
        kw: dict[str, Any] = {}
        default = cls()
        for f in dataclasses.fields(cls):
            d = getattr(default, f.name)
            if isinstance(d, tuple):
                items = [values.get(f"{f.name}[{k}]", d[k - 1]) for k in range(1, len(d) + 1)]
                kw[f.name] = tuple(items)
            else:
                kw[f.name] = values.get(f.name, d)
        return cls(**kw)


def _per_joint(ankle_hip_roll: float, hip_pitch_knee: float) -> tuple[float, ...]:
    return tuple(ankle_hip_roll if i in _ANKLE_OR_HIP_ROLL else hip_pitch_knee
                 for i in range(N_JOINTS))


_EC45_FLAT_NO_LOAD = 4380.0 * 2.0 * math.pi / 60.0  # [rad/s] maxon EC 45 flat, 24 V
_GEAR = 100.0  # [-] harmonic drive ratio

PRESETS: dict[str, dict[str, Any]] = {
    "ideal": {},
    "harmonic-drive": {
        # reflected rotor inertia N² J_m, J_m ≈ 1e-4 kg·m² at N = 100 (REFERENCES §9)
        "armature": (1.0,) * N_JOINTS,  # [kg·m²]
        # viscous friction of the gear and motor: an estimate (docs/plant.md)
        "joint_damping": (1.0,) * N_JOINTS,  # [N·m·s/rad]
        # backdrive torque < 2.7 N·m (Zhu et al. 2021, 7:1 knee orthosis; a lower bound)
        "coulomb_friction": (2.7,) * N_JOINTS,  # [N·m]
        # 62.4 Hz torque bandwidth (Yu et al. 2020): 1/(2π·62.4 Hz)
        "torque_time_constant": 1.0 / (2.0 * math.pi * 62.4),  # [s]
        # one EtherCAT cycle at the bench's 1 kHz control rate (1–4 ms on exoskeletons)
        "actuation_delay": 1e-3,  # [s]
        # motor no-load speed / gear ratio
        "no_load_speed": (_EC45_FLAT_NO_LOAD / _GEAR,) * N_JOINTS,  # [rad/s]
        # MARCH 8 absolute encoders: 14 bit ankles and hip ab/adduction, 20 bit hip
        # flexion and knees (project-march/ProjectMarch, march8.yaml)
        "encoder_bits": tuple(int(b) for b in _per_joint(14, 20)),  # [bit]
        # MEMS IMU: 0.5° attitude, 0.0027 rad/s rate noise (docs/plant.md)
        "imu_noise": math.radians(0.5),  # [rad]
        "imu_rate_noise": 0.0027,  # [rad/s]
        # insole load cells: an estimate (docs/plant.md)
        "force_sensor_noise": 5.0,  # [N]
        "noise_seed": 0,
    },
}
"""Named actuator presets: FMU parameter values by field name (arrays as tuples)."""

ACTUATOR_PRESETS: tuple[str, ...] = tuple(PRESETS)
"""Preset names (``[plant] actuators``)."""


def preset_parameters(name: str) -> dict[str, float | int]:
    """FMU parameter start values of preset ``name`` by FMI name (``armature[1]`` …).

    Raises ``KeyError`` naming the presets for an unknown ``name``.
    """
    if name not in PRESETS:
        raise KeyError(f"unknown actuator preset {name!r} (one of {', '.join(PRESETS)})")
    out: dict[str, float | int] = {}
    for key, value in PRESETS[name].items():
        if isinstance(value, tuple):
            for k, v in enumerate(value, start=1):
                out[f"{key}[{k}]"] = v
        else:
            out[key] = value
    return out

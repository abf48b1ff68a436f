"""The FMU's variables (public contract): names, types, causalities, units, descriptions.

One :class:`~fmukit.variables.VariableTable` serves the slave (:mod:`plant_fmu.fmu`) and the
modelDescription post-processing. Value references (the table's numbering): all Reals first
(outputs, inputs, parameters), then Booleans, Integers, Strings.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from fmukit.variables import Declaration, Variable, VariableTable
from plant_fmu.actuators import ActuatorParams
from plant_fmu.outputs import BOOL_OUTPUTS, REAL_OUTPUTS
from plant_fmu.params import N_JOINTS, STAIR_START, ExoParams

__all__ = ["REAL_PARAMETERS", "TABLE", "VARIABLES", "by_name", "exo_params", "parameter_values"]


def _declarations() -> list[Declaration]:
    p, a = ExoParams(), ActuatorParams()
    out: list[Declaration] = []
    for name, n, unit, desc in REAL_OUTPUTS:
        out.append(Declaration(
            name, "Real", "output", unit, size=None if n == 1 else n,
            description=(f"{desc} [{unit}]" if n == 1
                         else lambda k, d=desc, n=n, u=unit: f"{d} ({k} of {n}) [{u}]")))
    out += [
        Declaration("tau", "Real", "input", "N.m", size=N_JOINTS, start=0.0,
                    description=lambda j: f"joint torque of joint {j} (Table 1 numbering) "
                                          "[N.m]"),
        Declaration("F_ext", "Real", "input", "N", size=3, start=0.0,
                    description=lambda k: "external force on the pelvis origin, world "
                                          f"{'xyz'[k - 1]} [N]"),
        Declaration("body_mass", "Real", "parameter", "kg", "wearer body mass M [kg]",
                    p.body_mass),
        Declaration("body_height", "Real", "parameter", "m", "wearer height H [m]",
                    p.body_height),
        Declaration("payload_mass", "Real", "parameter", "kg", "payload on the pelvis [kg]",
                    p.payload_mass),
        Declaration("foot_width", "Real", "parameter", "m", "foot plate width [m]",
                    p.foot_width),
        Declaration("friction", "Real", "parameter", "1", "foot-ground Coulomb friction [1]",
                    p.friction),
        Declaration("stair_rise", "Real", "parameter", "m", "stair step height [m]", 0.10),
        Declaration("stair_run", "Real", "parameter", "m", "stair step depth [m]", 0.30),
        Declaration("stair_start", "Real", "parameter", "m", "x of the first stair edge [m]",
                    STAIR_START),
        Declaration("start_x", "Real", "parameter", "m",
                    "initial x of the ankle midpoint [m]", 0.0),
        Declaration("start_y", "Real", "parameter", "m",
                    "initial y of the ankle midpoint [m]", 0.0),
        Declaration("dart_step", "Real", "parameter", "s", "DART internal time step [s]",
                    1e-3),
        Declaration("armature", "Real", "parameter", "kg.m2", size=N_JOINTS,
                    start=tuple(p.armature),
                    description=lambda j: f"actuator reflected inertia of joint {j} [kg.m2]"),
        Declaration("q0", "Real", "parameter", "rad", size=N_JOINTS, start=tuple(p.q0),
                    description=lambda j: f"initial angle of joint {j} [rad]"),
        # actuators and sensors (plant_fmu.actuators; defaults: the ideal joint)
        Declaration("joint_damping", "Real", "parameter", "N.m.s/rad", size=N_JOINTS,
                    start=a.joint_damping,
                    description=lambda j: f"viscous friction of joint {j} [N.m.s/rad]"),
        Declaration("coulomb_friction", "Real", "parameter", "N.m", size=N_JOINTS,
                    start=a.coulomb_friction,
                    description=lambda j: f"Coulomb friction of joint {j} [N.m]"),
        Declaration("torque_time_constant", "Real", "parameter", "s",
                    "first-order lag from torque command to joint torque, 0 = none [s]",
                    a.torque_time_constant),
        Declaration("actuation_delay", "Real", "parameter", "s",
                    "delay of the torque command, whole DART steps, 0 = none [s]",
                    a.actuation_delay),
        Declaration("no_load_speed", "Real", "parameter", "rad/s", size=N_JOINTS,
                    start=a.no_load_speed,
                    description=lambda j: f"speed of joint {j} where its available torque "
                                          "falls to 0, 0 = no limit [rad/s]"),
        Declaration("imu_noise", "Real", "parameter", "rad",
                    "standard deviation of the pelvis attitude noise [rad]", a.imu_noise),
        Declaration("imu_rate_noise", "Real", "parameter", "rad/s",
                    "standard deviation of the pelvis angular rate noise [rad/s]",
                    a.imu_rate_noise),
        Declaration("force_sensor_noise", "Real", "parameter", "N",
                    "standard deviation of each foot's measured load [N]",
                    a.force_sensor_noise),
    ]
    out += [Declaration(name, "Boolean", "output", None, desc) for name, desc in BOOL_OUTPUTS]
    out += [
        Declaration("stair_count", "Integer", "parameter", None,
                    "number of stair steps (terrain = stairs)", 4),
        Declaration("encoder_bits", "Integer", "parameter", None, size=N_JOINTS,
                    start=a.encoder_bits,
                    description=lambda j: f"encoder resolution of joint {j} over 2 pi [bit], "
                                          "0 = exact angle, velocity and acceleration"),
        Declaration("noise_seed", "Integer", "parameter", None,
                    "seed of the sensor noise generator", a.noise_seed),
        Declaration("base", "String", "parameter", None,
                    "floating (free pelvis) or fixed (pelvis welded to the world)", "floating"),
        Declaration("terrain", "String", "parameter", None, "flat or stairs", "flat"),
    ]
    return out


TABLE = VariableTable(_declarations())
"""The plant FMU's variable table."""

VARIABLES: tuple[Variable, ...] = TABLE.variables
"""All variables; the value reference of ``VARIABLES[i]`` is ``i``."""

REAL_PARAMETERS: tuple[str, ...] = TABLE.names(type="Real", causality="parameter")
"""Names of the Real parameters in value-reference order."""


def by_name() -> dict[str, int]:
    """Value reference of every variable by name."""
    return TABLE.by_name()


def parameter_values(given: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """Every parameter of the FMU by name: its start value, replaced by ``given``'s."""
    values = {v.name: v.value for v in TABLE if v.causality == "parameter"}
    values.update({k: v for k, v in (given or {}).items() if k in values})
    return values


def exo_params(r: Mapping[str, Any]) -> ExoParams:
    """The physical parameters the FMU builds from its parameter values ``r`` (by name,
    e.g. :func:`parameter_values`)."""
    return ExoParams(
        body_mass=r["body_mass"], body_height=r["body_height"],
        payload_mass=r["payload_mass"], foot_width=r["foot_width"],
        friction=r["friction"],
        armature=tuple(r[f"armature[{j}]"] for j in range(1, N_JOINTS + 1)),
        q0=tuple(r[f"q0[{j}]"] for j in range(1, N_JOINTS + 1)))

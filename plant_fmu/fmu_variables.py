"""The FMU's variables (public contract): names, types, causalities, units, descriptions.

One table serves the slave (:mod:`plant_fmu.fmu`, value references in table order) and the
modelDescription post-processing (:mod:`plant_fmu.model_description`). Value references:
all Reals first (outputs, inputs, parameters), then Booleans, Integers, Strings.
"""

from __future__ import annotations

from dataclasses import dataclass

from plant_fmu.outputs import BOOL_OUTPUTS, REAL_OUTPUTS
from plant_fmu.params import N_JOINTS, STAIR_START, ExoParams

__all__ = ["REAL_PARAMETERS", "VARIABLES", "Variable", "by_name", "indexed"]


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable.

    Attributes
    ----------
    name : str
        FMI name (``tau[3]``, ``body_mass`` …).
    type : str
        ``Real``, ``Boolean``, ``Integer`` or ``String``.
    causality : str
        ``output``, ``input`` or ``parameter``.
    unit : str or None
        Unit (Reals only; ``"1"`` for dimensionless).
    description : str
        Human-readable description with the unit.
    start : object
        Start value (inputs and parameters), None for outputs.
    """

    name: str
    type: str
    causality: str
    unit: str | None
    description: str
    start: object = None


def indexed(name: str, n: int) -> list[str]:
    """``[name[1], …, name[n]]`` (FMI structured naming, 1-based)."""
    return [f"{name}[{k}]" for k in range(1, n + 1)]


def _build() -> tuple[Variable, ...]:
    p = ExoParams()
    out: list[Variable] = []
    for name, n, unit, desc in REAL_OUTPUTS:
        names = [name] if n == 1 else indexed(name, n)
        for k, fmi_name in enumerate(names):
            suffix = "" if n == 1 else f" ({k + 1} of {n})"
            out.append(Variable(fmi_name, "Real", "output", unit, f"{desc}{suffix} [{unit}]"))
    for j, fmi_name in enumerate(indexed("tau", N_JOINTS)):
        out.append(Variable(fmi_name, "Real", "input", "N.m",
                            f"joint torque of joint {j + 1} (Table 1 numbering) [N.m]", 0.0))
    for k, fmi_name in enumerate(indexed("F_ext", 3)):
        out.append(Variable(fmi_name, "Real", "input", "N",
                            f"external force on the pelvis origin, world {'xyz'[k]} [N]", 0.0))
    out += [
        Variable("body_mass", "Real", "parameter", "kg", "wearer body mass M [kg]",
                 p.body_mass),
        Variable("body_height", "Real", "parameter", "m", "wearer height H [m]",
                 p.body_height),
        Variable("payload_mass", "Real", "parameter", "kg", "payload on the pelvis [kg]",
                 p.payload_mass),
        Variable("foot_width", "Real", "parameter", "m", "foot plate width [m]",
                 p.foot_width),
        Variable("friction", "Real", "parameter", "1", "foot-ground Coulomb friction [1]",
                 p.friction),
        Variable("stair_rise", "Real", "parameter", "m", "stair step height [m]", 0.10),
        Variable("stair_run", "Real", "parameter", "m", "stair step depth [m]", 0.30),
        Variable("stair_start", "Real", "parameter", "m", "x of the first stair edge [m]",
                 STAIR_START),
        Variable("start_x", "Real", "parameter", "m",
                 "initial x of the ankle midpoint [m]", 0.0),
        Variable("start_y", "Real", "parameter", "m",
                 "initial y of the ankle midpoint [m]", 0.0),
        Variable("dart_step", "Real", "parameter", "s", "DART internal time step [s]", 1e-3),
    ]
    for j, fmi_name in enumerate(indexed("armature", N_JOINTS)):
        out.append(Variable(fmi_name, "Real", "parameter", "kg.m2",
                            f"actuator reflected inertia of joint {j + 1} [kg.m2]",
                            p.armature[j]))
    for j, fmi_name in enumerate(indexed("q0", N_JOINTS)):
        out.append(Variable(fmi_name, "Real", "parameter", "rad",
                            f"initial angle of joint {j + 1} [rad]", p.q0[j]))
    for name, desc in BOOL_OUTPUTS:
        out.append(Variable(name, "Boolean", "output", None, desc))
    out.append(Variable("stair_count", "Integer", "parameter", None,
                        "number of stair steps (terrain = stairs)", 4))
    out.append(Variable("base", "String", "parameter", None,
                        "floating (free pelvis) or fixed (pelvis welded to the world)",
                        "floating"))
    out.append(Variable("terrain", "String", "parameter", None, "flat or stairs", "flat"))
    return tuple(out)


VARIABLES: tuple[Variable, ...] = _build()
"""All variables; the value reference of ``VARIABLES[i]`` is ``i``."""

REAL_PARAMETERS: tuple[str, ...] = tuple(v.name for v in VARIABLES
                                         if v.type == "Real" and v.causality == "parameter")
"""Names of the Real parameters in value-reference order."""


def by_name() -> dict[str, int]:
    """Value reference of every variable by name."""
    return {v.name: i for i, v in enumerate(VARIABLES)}

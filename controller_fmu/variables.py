"""The controller FMU's variables (public contract): inputs, outputs, parameters.

Inputs carry the names and units of the plant outputs the in-process controller reads, so
that every connection plant → controller is name-to-name; outputs are the joint torques
``tau[1..10]`` (the plant's input names) and the stabilised reference ``q_ref[1..10]``.
Parameters: ``controller_type``, the sample period ``dt``, the nominal model
(:data:`NOMINAL_KEYS` and ``armature[i]``), the actuator preset whose packaged gains the law
uses (``actuators``), every :class:`~controller.gait.config.GaitConfig` field as
``gait.<name>`` and every :class:`~controller.stabilizer.config.StabilizerConfig` field as
``stabilizer.<name>``. Value references: Reals first (inputs, outputs, parameters), then
Booleans, Integers, Strings, in table order.
"""

from __future__ import annotations

import dataclasses

from controller.gait.config import GaitConfig
from controller.stabilizer.config import StabilizerConfig
from fmukit.model_description import UNITS as MECHANICS_UNITS
from fmukit.variables import Declaration, Variable, VariableTable, indexed
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = ["GAIT_UNITS", "INPUTS", "NOMINAL_KEYS", "OPTIONAL_ZERO", "STABILIZER_OPTIONAL_ZERO",
           "STABILIZER_PRESET_DEFAULT", "STABILIZER_UNITS", "TABLE", "UNITS", "VARIABLES",
           "by_name", "parameter_names", "stabilizer_none"]

INPUTS: tuple[tuple[str, str], ...] = tuple(
    [(n, "rad") for n in indexed("q", N_JOINTS)]
    + [(n, "rad/s") for n in indexed("dq", N_JOINTS)]
    + [(n, "rad/s2") for n in indexed("ddq", N_JOINTS)]
    + [(n, "rad") for n in indexed("pelvis_rpy", 3)]
    + [("F_z_right", "N"), ("F_z_left", "N")]
    + [(n, "m") for n in indexed("cop_right", 2) + indexed("cop_left", 2)]
    + [(n, "rad/s") for n in indexed("pelvis_omega", 3)])
"""(name, unit) of the inputs, in value-reference order: the plant outputs read by the
joint law (``q``, ``dq``, ``ddq``) and by the stabiliser (``q``, pelvis attitude, foot loads
and CoPs, and the IMU rate of its attitude filter, ``stabilizer.T_attitude``)."""

NOMINAL_KEYS: tuple[tuple[str, str, str], ...] = (
    ("body_mass", "kg", "wearer body mass M of the nominal model"),
    ("body_height", "m", "wearer height H of the nominal model"),
    ("payload_mass", "kg", "payload on the pelvis of the nominal model"),
    ("friction", "1", "foot-ground friction of the nominal model"),
    ("foot_width", "m", "foot plate width of the nominal model"),
)
"""The nominal-model parameters (:class:`~plant_fmu.params.ExoParams` fields)."""

_S, _M, _RAD, _ONE = "s", "m", "rad", "1"
GAIT_UNITS: dict[str, str] = {
    "T_c": _S, "T_d": _S, "T_o": _S, "D_s": _M, "L": _M, "H": _M, "z_h": _M, "x_sd": _M,
    "x_ed": _M, "y_sd": _M, "y_ed": _M, "x_start": _M, "x_stop": _M, "y_start": _M,
    "y_stop": _M, "y_sd_start": _M, "y_sd_stop": _M, "stair_rise": _M, "stair_run": _M, "stair_start": _M, "stair_H": _M,
    "stair_hip_lead": _ONE, "stair_foot_pitch": _RAD, "stair_heel_off": _RAD,
    "t_rest": _S, "T_start": _S,
    "T_stop": _S, "dt": _S, "dt_opt": _S}
"""Unit of every Real :class:`GaitConfig` field."""

OPTIONAL_ZERO: tuple[str, ...] = ("T_o", "L")
"""Gait fields that may be ``None`` (derived); the FMU parameter 0.0 stands for ``None``."""

STABILIZER_UNITS: dict[str, str] = {
    "preview_horizon": _S, "zmp_inset_y": _M, "K1": _ONE, "K2": _S, "k_ankle": "rad/(s.N.m)",
    "T_ankle": _S, "max_ankle_offset": _RAD, "cop_margin": _M, "T_level": _S,
    "T_pelvis": _S, "landing_depth": _M, "T_landing": _S, "T_reanchor": _S,
    "max_reanchor": _M, "f_min": "N", "T_vel": _S, "dcm_gain": "1/s", "T_settle": _S,
    "T_swing": _S, "max_swing_correction": _M, "step_gain": _ONE, "step_deadband": _M,
    "max_step_adjust": _M, "step_max_length": _M, "step_min_width": _M,
    "step_max_width": _M, "step_speed": "m/s", "step_freeze": _S, "step_reach": _S,
    "contact_on": "N", "contact_off": "N", "k_force": "m/(N.s)", "T_force": _S,
    "max_force_offset": _M, "T_force_filter": _S, "T_attitude": _S}
"""Unit of every Real :class:`StabilizerConfig` field."""

UNITS: dict[str, dict[str, int]] = {
    **MECHANICS_UNITS, "rad/(s.N.m)": {"kg": -1, "m": -2, "s": 1, "rad": 1}, "1/s": {"s": -1},
    "m/(N.s)": {"kg": -1, "s": 1}}
"""The FMU's units: the kit's mechanics units plus the stabiliser's admittance gain."""

STABILIZER_OPTIONAL_ZERO: tuple[str, ...] = ("K1", "K2")
"""Stabiliser fields that may be ``None`` (derived from ``dcm_gain``: the DCM law); the FMU
parameter 0.0 stands for ``None``."""

STABILIZER_PRESET_DEFAULT: tuple[str, ...] = ("T_attitude",)
"""Stabiliser fields whose ``None`` is the ``actuators`` preset's default
(:meth:`~controller.stabilizer.config.StabilizerConfig.for_actuators`); the FMU parameter
-1 stands for ``None`` (0 is a value: the filter off)."""


def stabilizer_none(name: str) -> float:
    """The FMU parameter value that stands for ``None`` in stabiliser field ``name``:
    -1 for :data:`STABILIZER_PRESET_DEFAULT`, else 0."""
    return -1.0 if name in STABILIZER_PRESET_DEFAULT else 0.0


def _declarations() -> list[Declaration]:
    out = [Declaration(name, "Real", "input", unit, f"measured plant output {name} [{unit}]",
                       0.0) for name, unit in INPUTS]
    out += [
        Declaration("tau", "Real", "output", "N.m", size=N_JOINTS,
                    description=lambda j: f"joint torque command of joint {j}, computed from "
                                          "the inputs at the start of the step and held over "
                                          "it [N.m]"),
        Declaration("q_ref", "Real", "output", "rad", size=N_JOINTS,
                    description=lambda j: f"stabilised reference of joint {j} tracked over "
                                          "the step [rad]"),
        Declaration("dt", "Real", "parameter", "s",
                    "sample period = communication step size [s]", 1e-3),
    ]
    p = ExoParams()
    out += [Declaration(key, "Real", "parameter", unit, f"{desc} [{unit}]",
                        float(getattr(p, key))) for key, unit, desc in NOMINAL_KEYS]
    out.append(Declaration("armature", "Real", "parameter", "kg.m2", size=N_JOINTS,
                           start=tuple(float(a) for a in p.armature),
                           description=lambda j: "reflected rotor inertia of joint "
                                                 f"{j} in the nominal model [kg.m2]"))
    out.append(Declaration("controller_type", "String", "parameter", None,
                           "joint law: pid, tde-ipid or tde-ipidesmc", "tde-ipidesmc"))
    out.append(Declaration("actuators", "String", "parameter", None,
                           "actuator preset of the plant the law's packaged gains were "
                           "tuned on: ideal (controller/tuning.toml) or harmonic-drive "
                           "(controller/tuning_harmonic-drive.toml); also the stabiliser's "
                           "attitude-filter default (stabilizer.T_attitude = -1)", "ideal"))
    g, s = GaitConfig(), StabilizerConfig()
    for f in dataclasses.fields(GaitConfig):
        v = getattr(g, f.name)
        if f.name in GAIT_UNITS:
            unit = GAIT_UNITS[f.name]
            extra = " (0 = derived default)" if f.name in OPTIONAL_ZERO else ""
            out.append(Declaration(f"gait.{f.name}", "Real", "parameter", unit,
                                   f"gait planner {f.name}{extra} [{unit}]",
                                   0.0 if v is None else float(v)))
        else:
            out.append(Declaration(f"gait.{f.name}", _fmi_type(v), "parameter", None,
                                   f"gait planner {f.name}", v))
    for key, unit in (("bandwidth", "rad/s"), ("alpha_margin", "1"), ("s_pole_ratio", "1")):
        out.append(Declaration(f"controller.{key}", "Real", "parameter", unit,
                               f"joint-law tuning override {key}, 0 = tuning default [{unit}]",
                               0.0))
    for f in dataclasses.fields(StabilizerConfig):
        v = getattr(s, f.name)
        if isinstance(v, (bool, int)):
            out.append(Declaration(f"stabilizer.{f.name}", _fmi_type(v), "parameter", None,
                                   f"stabiliser {f.name}", v))
        else:
            unit = STABILIZER_UNITS[f.name]
            extra = (" (0 = derived from dcm_gain)" if f.name in STABILIZER_OPTIONAL_ZERO
                     else " (-1 = the actuators preset's default, 0 = off)"
                     if f.name in STABILIZER_PRESET_DEFAULT else "")
            out.append(Declaration(f"stabilizer.{f.name}", "Real", "parameter", unit,
                                   f"stabiliser {f.name}{extra} [{unit}]",
                                   stabilizer_none(f.name) if v is None else float(v)))
    return out


def _fmi_type(value: object) -> str:
    """FMI type of a non-Real configuration value."""
    return ("Boolean" if isinstance(value, bool) else "Integer" if isinstance(value, int)
            else "String")


TABLE = VariableTable(_declarations())
"""The controller FMU's variable table."""

VARIABLES: tuple[Variable, ...] = TABLE.variables
"""All variables; the value reference of ``VARIABLES[i]`` is ``i``."""


def by_name() -> dict[str, int]:
    """Value reference of every variable by name."""
    return TABLE.by_name()


def parameter_names() -> tuple[str, ...]:
    """Names of all parameters, in value-reference order."""
    return TABLE.names(causality="parameter")

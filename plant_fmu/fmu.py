"""FMI 2.0 Co-Simulation slave of the plant: a thin pythonfmu adapter over ExoPlant.

Values live in one array per FMI type, indexed by value reference (table
:data:`plant_fmu.fmu_variables.VARIABLES`), so a ``fmi2GetReal`` of all outputs is one numpy
fancy-index and one ``tolist``. Parameters are read when the plant is built: at the first
output read in Initialization Mode or at ``fmi2ExitInitializationMode``; a bad value raises
:class:`~plant_fmu.errors.ParameterError`, logged under ``logStatusError`` and returned as
``fmi2Error``. Parameters cannot change after initialisation.

FMU state (get/set/serialise) is the full :class:`~plant_fmu.state.PlantState` (DART
positions, velocities, accelerations, held inputs, cached outputs) plus the FMI value arrays.

pythonfmu 0.7 workarounds (docs/plant.md, "pythonfmu 0.7 defects and the workarounds here"):
its C++ ``findClass`` calls
``Py_DECREF`` on the borrowed module dict at every instantiation, and on any Python exception
it drops its references to the instance, class and log queue and drops them again in
``fmi2FreeInstance``. Both leave reference counts one below the number of real references,
so the cycle collector or interpreter shutdown frees live objects (heap corruption, crash at
exit). :func:`~plant_fmu.pythonfmu_workarounds.balance_decref` adds the missing count back
with ``Py_IncRef`` (an ownerless reference, which the collector treats as external: the
object is leaked, never freed early); a reference held in a Python container would not do,
because the collector sees it. The
module dict is balanced by the FMU's slave module, :mod:`plant_fmu.slave_module`, which
imports this class (so that pythonfmu's per-instance re-execution creates no new class).
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from plant_fmu.fmu_variables import REAL_PARAMETERS, VARIABLES, Variable
from plant_fmu.outputs import N_REAL_OUTPUTS
from plant_fmu.params import N_JOINTS, ExoParams
from plant_fmu.plant import ExoPlant
from plant_fmu.pythonfmu_workarounds import balance_decref as _balance_decref
from plant_fmu.pythonfmu_workarounds import guarded as _guarded
from plant_fmu.state import PlantState

__all__ = ["MODEL_NAME", "ExoPlantSlave"]

MODEL_NAME = "ExoPlant"
"""FMI model name and model identifier (``ExoPlant.fmu``, ``binaries/*/ExoPlant.so``)."""

_REALS = [v for v in VARIABLES if v.type == "Real"]
_N_REAL = len(_REALS)
_VR_TAU = N_REAL_OUTPUTS
_VR_FEXT = _VR_TAU + N_JOINTS
_VR_PARAM = _VR_FEXT + 3
_N_BOOL = sum(v.type == "Boolean" for v in VARIABLES)
_VR_BOOL = _N_REAL
_VR_INT = _VR_BOOL + _N_BOOL
_VR_STR = _VR_INT + 1
_PARAM_SLICE = slice(_VR_PARAM, _VR_PARAM + len(REAL_PARAMETERS))
_OUTPUT_VRS = list(range(N_REAL_OUTPUTS))
_INPUT_VRS = list(range(_VR_TAU, _VR_PARAM))
_TAU_VRS = list(range(_VR_TAU, _VR_FEXT))
_BOOL_VRS = list(range(_VR_BOOL, _VR_BOOL + _N_BOOL))


class ExoPlantSlave(Fmi2Slave):
    """The ExoPlant FMU (see :mod:`plant_fmu.fmu_variables` for its variables)."""

    author = "exocosim"
    description = ("10-DOF lower-limb exoskeleton + wearer on DART (paper section 2): joint "
                   "torques in; joint, pelvis, CoM, contact, CoP/ZMP outputs")
    version = "0.1.0"
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = {
        "logStatusWarning": "Log messages with fmi2Warning status.",
        "logStatusDiscard": "Log messages with fmi2Discard status.",
        "logStatusError": "Log messages with fmi2Error status (bad parameter, divergence).",
        "logStatusFatal": "Log messages with fmi2Fatal status.",
        "logAll": "Log all messages.",
    }

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.modelName = MODEL_NAME
        self._real = np.array([0.0 if v.start is None else float(v.start) for v in _REALS])
        self._bool = np.zeros(_N_BOOL, dtype=bool)
        self._int = [int(VARIABLES[_VR_INT].start)]  # type: ignore[arg-type]
        self._str = [str(VARIABLES[_VR_STR].start), str(VARIABLES[_VR_STR + 1].start)]
        self._plant: ExoPlant | None = None
        self._params_dirty = True
        self._inputs_dirty = True
        self._f_ext_held: list[float] | None = None  # F_ext the plant holds [N], if known
        self._initialized = False
        for vr, v in enumerate(VARIABLES):
            self.register_variable(self._make_variable(vr, v))

    # ------------------------------------------------------------------ variables
    def _make_variable(self, vr: int, v: Variable) -> Real | Boolean | Integer | String:
        causality = getattr(Fmi2Causality, v.causality)
        kw: dict[str, Any] = {"causality": causality, "description": v.description}
        if v.causality == "parameter":
            kw.update(variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact)
        elif v.type in ("Real",):
            kw.update(variability=Fmi2Variability.continuous)
        else:
            kw.update(variability=Fmi2Variability.discrete)
        if v.type == "Real":
            return Real(v.name, getter=lambda: self._real[vr],
                        setter=lambda x: self.set_real([vr], [x]), **kw)
        if v.type == "Boolean":
            k = vr - _VR_BOOL
            return Boolean(v.name, getter=lambda: self._bool[k], **kw)
        if v.type == "Integer":
            return Integer(v.name, getter=lambda: self._int[0],
                           setter=lambda x: self.set_integer([vr], [x]), **kw)
        k = vr - _VR_STR
        return String(v.name, getter=lambda: self._str[k],
                      setter=lambda x: self.set_string([vr], [x]), **kw)

    def _on_error(self, exc: BaseException) -> None:
        """Log ``exc`` with a category and balance pythonfmu's references (caller re-raises)."""
        self.log(f"{type(exc).__name__}: {exc}", Fmi2Status.error, "logStatusError")
        _balance_decref(self, type(self), self.log_queue)  # dropped twice by pythonfmu
        self._plant = None

    # ------------------------------------------------------------------ plant
    def _ensure_plant(self) -> ExoPlant:
        if self._plant is None or self._params_dirty:
            r = dict(zip(REAL_PARAMETERS, self._real[_PARAM_SLICE].tolist()))
            params = ExoParams(
                body_mass=r["body_mass"], body_height=r["body_height"],
                payload_mass=r["payload_mass"], foot_width=r["foot_width"],
                friction=r["friction"],
                armature=tuple(r[f"armature[{j}]"] for j in range(1, N_JOINTS + 1)),
                q0=tuple(r[f"q0[{j}]"] for j in range(1, N_JOINTS + 1)))
            plant = ExoPlant(params, base=self._str[0], terrain=self._str[1],
                             stair_count=self._int[0], stair_rise=r["stair_rise"],
                             stair_run=r["stair_run"], stair_start=r["stair_start"],
                             dart_step=r["dart_step"])
            plant.reset(position=(r["start_x"], r["start_y"]))
            self._plant = plant
            self._params_dirty = False
            self._inputs_dirty = True
            self._f_ext_held = [0.0, 0.0, 0.0]  # a fresh plant holds no external force
            self._copy_outputs()
        return self._plant

    def _copy_outputs(self) -> None:
        assert self._plant is not None
        self._real[:N_REAL_OUTPUTS] = self._plant.output_vector()
        self._bool[:] = self._plant.output_flags()

    # ------------------------------------------------------------------ FMI calls
    @_guarded
    def enter_initialization_mode(self) -> None:
        self._initialized = False

    @_guarded
    def exit_initialization_mode(self) -> None:
        self._ensure_plant()
        self._initialized = True

    @_guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        plant = self._plant
        if plant is None or not self._initialized:
            raise RuntimeError("fmi2DoStep before fmi2ExitInitializationMode")
        if abs(current_time - plant.time) > 1e-9 * max(1.0, abs(current_time)):
            raise RuntimeError(f"fmi2DoStep at t = {current_time!r} s but the plant is at "
                               f"t = {plant.time!r} s")
        if self._inputs_dirty:
            plant.set_torques(self._real[_VR_TAU:_VR_FEXT])
            f_ext = self._real[_VR_FEXT:_VR_PARAM].tolist()
            if f_ext != self._f_ext_held:  # the common case: F_ext unchanged, still held
                plant.set_external_force(f_ext)
                self._f_ext_held = f_ext
            self._inputs_dirty = False
        plant.advance(step_size)
        self._real[:N_REAL_OUTPUTS] = plant.output_vector()
        self._bool[:] = plant.output_flags()
        return True

    @_guarded
    def get_real(self, vrs: list[int]) -> list[float]:
        if not self._initialized and self._plant is None and vrs and min(vrs) < _VR_TAU:
            self._ensure_plant()  # outputs asked for in Initialization Mode
        if vrs == _OUTPUT_VRS:  # the common request: all real outputs
            return self._real[:N_REAL_OUTPUTS].tolist()
        if vrs and (min(vrs) < 0 or max(vrs) >= _N_REAL):
            raise TypeError(f"value references {vrs} include a non-Real variable")
        return self._real[vrs].tolist()

    @_guarded
    def set_real(self, vrs: list[int], values: list[float]) -> None:
        if vrs == _INPUT_VRS:  # the common request: all inputs
            self._real[_VR_TAU:_VR_PARAM] = values
            self._inputs_dirty = True
            return
        if vrs == _TAU_VRS:  # the other common one: the torques alone (F_ext unconnected)
            self._real[_VR_TAU:_VR_FEXT] = values
            self._inputs_dirty = True
            return
        if not vrs:
            return
        lo, hi = min(vrs), max(vrs)
        if lo < _VR_TAU or hi >= _N_REAL:
            bad = next(v for v in vrs if v < _VR_TAU or v >= _N_REAL)
            raise TypeError(f"variable {self._name(bad)} is not a settable Real")
        if hi >= _VR_PARAM:
            self._check_tunable(next(v for v in vrs if v >= _VR_PARAM))
            self._params_dirty = True
        self._real[vrs] = values
        self._inputs_dirty = True

    @_guarded
    def get_boolean(self, vrs: list[int]) -> list[bool]:
        if not self._initialized and self._plant is None:
            self._ensure_plant()
        if vrs == _BOOL_VRS:
            return self._bool.tolist()
        if vrs and (min(vrs) < _VR_BOOL or max(vrs) >= _VR_INT):
            raise TypeError(f"value references {vrs} include a non-Boolean variable")
        return [bool(b) for b in self._bool[[v - _VR_BOOL for v in vrs]]]

    @_guarded
    def set_boolean(self, vrs: list[int], values: list[bool]) -> None:
        if vrs:
            raise TypeError(f"variable {self._name(vrs[0])} is an output, not settable")

    @_guarded
    def get_integer(self, vrs: list[int]) -> list[int]:
        if any(v != _VR_INT for v in vrs):
            raise TypeError(f"value references {vrs} include a non-Integer variable")
        return [self._int[0] for _ in vrs]

    @_guarded
    def set_integer(self, vrs: list[int], values: list[int]) -> None:
        for v, x in zip(vrs, values):
            if v != _VR_INT:
                raise TypeError(f"variable {self._name(v)} is not an Integer")
            self._check_tunable(v)
            self._int[0] = int(x)
            self._params_dirty = True

    @_guarded
    def get_string(self, vrs: list[int]) -> list[str]:
        if any(not _VR_STR <= v < _VR_STR + 2 for v in vrs):
            raise TypeError(f"value references {vrs} include a non-String variable")
        return [self._str[v - _VR_STR] for v in vrs]

    @_guarded
    def set_string(self, vrs: list[int], values: list[str]) -> None:
        for v, x in zip(vrs, values):
            if not _VR_STR <= v < _VR_STR + 2:
                raise TypeError(f"variable {self._name(v)} is not a String")
            self._check_tunable(v)
            self._str[v - _VR_STR] = str(x)
            self._params_dirty = True

    def _check_tunable(self, vr: int) -> None:
        if self._initialized:
            raise ValueError(f"parameter {self._name(vr)} is fixed: it cannot change after "
                             "initialisation")

    @staticmethod
    def _name(vr: int) -> str:
        return VARIABLES[vr].name if 0 <= vr < len(VARIABLES) else f"<vr {vr}>"

    # ------------------------------------------------------------------ FMU state
    @_guarded
    def _get_fmu_state(self) -> dict[str, Any]:
        plant = self._plant
        return {"real": self._real.tolist(), "bool": self._bool.tolist(),
                "int": list(self._int), "str": list(self._str),
                "initialized": self._initialized, "params_dirty": self._params_dirty,
                "plant": None if plant is None or self._params_dirty
                else plant.save_state().to_bytes().decode("utf-8")}

    @_guarded
    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        if "error" in state:
            raise ValueError(state["error"])
        same_model = (self._plant is not None and not self._params_dirty
                      and state["real"][_PARAM_SLICE] == self._real[_PARAM_SLICE].tolist()
                      and state["int"] == self._int and state["str"] == self._str)
        self._real[:] = state["real"]
        self._bool[:] = state["bool"]
        self._int[:] = state["int"]
        self._str[:] = state["str"]
        self._initialized = bool(state["initialized"])
        if state["plant"] is not None:
            if not same_model:
                self._params_dirty = True
                self._ensure_plant()
            assert self._plant is not None
            self._plant.restore_state(PlantState.from_bytes(state["plant"].encode("utf-8")))
            self._f_ext_held = None  # the restored plant holds the state's F_ext
            self._copy_outputs()
        self._params_dirty = bool(state["params_dirty"]) or state["plant"] is None
        self._inputs_dirty = True

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return json.dumps(state).encode("utf-8")

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        # never raises: an exception here would hit pythonfmu's reference bug without an
        # instance to balance it; _set_fmu_state reports the problem instead
        try:
            out = json.loads(bytes(state).decode("utf-8"))
            if isinstance(out, dict) and {"real", "bool", "int", "str", "plant"} <= set(out):
                return out
            return {"error": "serialized FMU state lacks the ExoPlant fields"}
        except (UnicodeDecodeError, ValueError) as exc:
            return {"error": f"serialized FMU state is not ExoPlant JSON: {exc}"}

"""FMI 2.0 Co-Simulation slave of the controller: a thin pythonfmu adapter over ExoController.

Values live in one list per FMI type, indexed by value reference
(:data:`controller_fmu.variables.VARIABLES`). The controller is built from the parameters at
the first output read in Initialization Mode or at ``fmi2ExitInitializationMode`` (planning
the gait takes ~1-2 s); a bad parameter raises ``ConfigError`` naming it, logged under
``logStatusError`` and returned as an FMI error. Parameters cannot change afterwards.

``fmi2DoStep(t_k, h)`` samples the inputs set at ``t_k`` (the plant outputs at ``t_k``),
computes the torques and the reference of sample ``k`` and holds them as outputs over the
step: outputs change only in ``fmi2DoStep`` (no direct feedthrough). A Gauss-Seidel master
that steps this FMU before the plant applies ``tau_k = C(y_k)`` over ``[t_k, t_{k+1}]``,
exactly like the in-process controller. ``h`` must equal the parameter ``dt``.

FMU state (get/set/serialise): the FMI value lists plus
:meth:`~controller_fmu.core.ExoController.save_state` (stabiliser and law memory, exact).
pythonfmu 0.7 workarounds: :mod:`plant_fmu.pythonfmu_workarounds`.
"""

from __future__ import annotations

import base64
import json
from typing import Any

import numpy as np
from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from controller_fmu.core import N_INPUTS, ExoController
from controller_fmu.settings import ControllerSettings
from controller_fmu.variables import VARIABLES
from plant_fmu.fmu_variables import Variable
from plant_fmu.params import N_JOINTS
from plant_fmu.pythonfmu_workarounds import balance_decref, guarded

__all__ = ["MODEL_NAME", "ExoControllerSlave"]

MODEL_NAME = "ExoController"
"""FMI model name and model identifier (``ExoController.fmu``)."""

_TYPES = ("Real", "Boolean", "Integer", "String")
_N = {t: sum(v.type == t for v in VARIABLES) for t in _TYPES}
_VR0 = {t: sum(_N[u] for u in _TYPES[:i]) for i, t in enumerate(_TYPES)}
_VR_TAU = N_INPUTS
_VR_QREF = _VR_TAU + N_JOINTS
_VR_PARAM = _VR_QREF + N_JOINTS
_OUTPUT_VRS = list(range(_VR_TAU, _VR_PARAM))
_INPUT_VRS = list(range(N_INPUTS))


class ExoControllerSlave(Fmi2Slave):
    """The ExoController FMU (see :mod:`controller_fmu.variables` for its variables)."""

    author = "exocosim"
    description = ("Walking controller of the 10-DOF exoskeleton (paper sections 3-4): planned "
                   "ZMP gait, stabiliser and one joint law (pid, tde-ipid, tde-ipidesmc); "
                   "plant measurements in, joint torques out")
    version = "0.1.0"
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = {
        "logStatusWarning": "Log messages with fmi2Warning status.",
        "logStatusDiscard": "Log messages with fmi2Discard status.",
        "logStatusError": "Log messages with fmi2Error status (bad parameter, bad input).",
        "logStatusFatal": "Log messages with fmi2Fatal status.",
        "logAll": "Log all messages.",
    }

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.modelName = MODEL_NAME
        self._vals: dict[str, list[Any]] = {
            t: [(0.0 if t == "Real" else None) if v.start is None else v.start
                for v in VARIABLES if v.type == t] for t in _TYPES}
        self._core: ExoController | None = None
        self._params_dirty = True
        self._initialized = False
        for vr, v in enumerate(VARIABLES):
            self.register_variable(self._make_variable(vr, v))

    # ------------------------------------------------------------------ variables
    def _make_variable(self, vr: int, v: Variable) -> Real | Boolean | Integer | String:
        kw: dict[str, Any] = {"causality": getattr(Fmi2Causality, v.causality),
                              "description": v.description}
        if v.causality == "parameter":
            kw.update(variability=Fmi2Variability.fixed, initial=Fmi2Initial.exact)
        else:
            kw.update(variability=Fmi2Variability.continuous)
        k = vr - _VR0[v.type]
        vals = self._vals[v.type]
        cls = {"Real": Real, "Boolean": Boolean, "Integer": Integer, "String": String}[v.type]
        if v.causality == "output":
            return cls(v.name, getter=lambda: vals[k], **kw)
        setter = {"Real": self.set_real, "Boolean": self.set_boolean,
                  "Integer": self.set_integer, "String": self.set_string}[v.type]
        return cls(v.name, getter=lambda: vals[k], setter=lambda x: setter([vr], [x]), **kw)

    def _on_error(self, exc: BaseException) -> None:
        """Log ``exc`` with a category and balance pythonfmu's references (caller re-raises)."""
        self.log(f"{type(exc).__name__}: {exc}", Fmi2Status.error, "logStatusError")
        balance_decref(self, type(self), self.log_queue)  # dropped twice by pythonfmu

    def _parameters(self) -> dict[str, Any]:
        out = {}
        for vr, v in enumerate(VARIABLES):
            if v.causality == "parameter":
                out[v.name] = self._vals[v.type][vr - _VR0[v.type]]
        return out

    def _ensure_core(self) -> ExoController:
        if self._core is None or self._params_dirty:
            self._core = None
            core = ExoController(ControllerSettings.from_parameters(self._parameters()))
            self._core = core
            self._params_dirty = False
            self._copy_outputs()
        return self._core

    def _copy_outputs(self) -> None:
        assert self._core is not None
        r = self._vals["Real"]
        r[_VR_TAU:_VR_QREF] = self._core.tau.tolist()
        r[_VR_QREF:_VR_PARAM] = self._core.q_ref.tolist()

    # ------------------------------------------------------------------ FMI calls
    @guarded
    def enter_initialization_mode(self) -> None:
        self._initialized = False

    @guarded
    def exit_initialization_mode(self) -> None:
        self._ensure_core()
        self._initialized = True

    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        core = self._core
        if core is None or not self._initialized:
            raise RuntimeError("fmi2DoStep before fmi2ExitInitializationMode")
        dt = core.settings.dt
        if abs(step_size - dt) > 1e-9 * dt:
            raise ValueError(f"communication step {step_size!r} s differs from the sample "
                             f"period dt = {dt!r} s")
        core.step(current_time, np.array(self._vals["Real"][:N_INPUTS], dtype=float))
        self._copy_outputs()
        return True

    def _check(self, t: str, vrs: list[int], settable: bool) -> None:
        lo, n = _VR0[t], _N[t]
        for vr in vrs:
            if not lo <= vr < lo + n:
                raise TypeError(f"value reference {vr} is not a {t} variable")
            if settable:
                v = VARIABLES[vr]
                if v.causality == "output":
                    raise TypeError(f"variable {v.name} is an output, not settable")
                if v.causality == "parameter":
                    if self._initialized:
                        raise ValueError(f"parameter {v.name} is fixed: it cannot change "
                                         "after initialisation")
                    self._params_dirty = True

    @guarded
    def get_real(self, vrs: list[int]) -> list[float]:
        r = self._vals["Real"]
        if vrs == _OUTPUT_VRS:
            if not self._initialized and self._core is None:
                self._ensure_core()  # outputs asked for in Initialization Mode
            return r[_VR_TAU:_VR_PARAM]
        self._check("Real", vrs, False)
        if not self._initialized and self._core is None and any(
                _VR_TAU <= vr < _VR_PARAM for vr in vrs):
            self._ensure_core()
        return [r[vr] for vr in vrs]

    @guarded
    def set_real(self, vrs: list[int], values: list[float]) -> None:
        r = self._vals["Real"]
        if vrs == _INPUT_VRS:
            r[:N_INPUTS] = [float(x) for x in values]
            return
        self._check("Real", vrs, True)
        for vr, x in zip(vrs, values):
            r[vr] = float(x)

    def _get(self, t: str, vrs: list[int]) -> list[Any]:
        self._check(t, vrs, False)
        vals = self._vals[t]
        return [vals[vr - _VR0[t]] for vr in vrs]

    def _set(self, t: str, vrs: list[int], values: list[Any], conv: Any) -> None:
        self._check(t, vrs, True)
        vals = self._vals[t]
        for vr, x in zip(vrs, values):
            vals[vr - _VR0[t]] = conv(x)

    @guarded
    def get_boolean(self, vrs: list[int]) -> list[bool]:
        return self._get("Boolean", vrs)

    @guarded
    def set_boolean(self, vrs: list[int], values: list[bool]) -> None:
        self._set("Boolean", vrs, values, bool)

    @guarded
    def get_integer(self, vrs: list[int]) -> list[int]:
        return self._get("Integer", vrs)

    @guarded
    def set_integer(self, vrs: list[int], values: list[int]) -> None:
        self._set("Integer", vrs, values, int)

    @guarded
    def get_string(self, vrs: list[int]) -> list[str]:
        return self._get("String", vrs)

    @guarded
    def set_string(self, vrs: list[int], values: list[str]) -> None:
        self._set("String", vrs, values, str)

    # ------------------------------------------------------------------ FMU state
    @guarded
    def _get_fmu_state(self) -> dict[str, Any]:
        core = self._core
        return {"values": {t: list(v) for t, v in self._vals.items()},
                "initialized": self._initialized, "params_dirty": self._params_dirty,
                "core": None if core is None or self._params_dirty
                else base64.b64encode(core.save_state()).decode("ascii")}

    @guarded
    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        if "error" in state:
            raise ValueError(state["error"])
        same_model = (self._core is not None and not self._params_dirty
                      and all(state["values"][v.type][vr - _VR0[v.type]]
                              == self._vals[v.type][vr - _VR0[v.type]]
                              for vr, v in enumerate(VARIABLES)
                              if v.causality == "parameter"))
        for t in _TYPES:
            self._vals[t][:] = state["values"][t]
        self._initialized = bool(state["initialized"])
        if state["core"] is not None:
            if not same_model:
                self._params_dirty = True
                self._ensure_core()
            assert self._core is not None
            self._core.load_state(base64.b64decode(state["core"]))
            self._copy_outputs()
        self._params_dirty = bool(state["params_dirty"]) or state["core"] is None

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return json.dumps(state).encode("utf-8")

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        # never raises (pythonfmu's reference bug, no instance to balance it);
        # _set_fmu_state reports the problem instead
        try:
            out = json.loads(bytes(state).decode("utf-8"))
            if isinstance(out, dict) and {"values", "initialized", "core"} <= set(out):
                return out
            return {"error": "serialized FMU state lacks the ExoController fields"}
        except (UnicodeDecodeError, ValueError) as exc:
            return {"error": f"serialized FMU state is not ExoController JSON: {exc}"}

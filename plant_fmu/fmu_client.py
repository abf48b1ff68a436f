"""A small fmpy-based client of ``ExoPlant.fmu``: values move in one FMI call per type.

Used by the FMU tests and the benchmark; also a template for hosts. It keeps the FMI
lifecycle in one place (instantiate → parameters → initialise → steps → terminate → free),
records log messages with their category, and turns every FMI error into
:class:`FmuCallError` carrying the function name and the log.
"""

from __future__ import annotations

import json
import shutil
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType

import numpy as np
from numpy.typing import ArrayLike, NDArray

from plant_fmu.fmu_variables import VARIABLES, indexed
from plant_fmu.outputs import N_REAL_OUTPUTS
from plant_fmu.params import N_JOINTS

__all__ = ["FmuCallError", "FmuPlantClient", "FmuState", "LogRecord"]

LogRecord = tuple[int, str | None, str]
"""(fmi2Status, category or None when the FMU passed NULL, message)."""

_NO_FORCE = (0.0, 0.0, 0.0)
"""Default ``F_ext`` of :meth:`FmuPlantClient.set_inputs` [N]."""


class FmuCallError(RuntimeError):
    """An FMI function of the plant FMU failed.

    Attributes
    ----------
    function : str
        FMI function name (``fmi2ExitInitializationMode`` …).
    log : list of LogRecord
        The FMU's log messages up to the failure.
    """

    def __init__(self, function: str, log: list[LogRecord], cause: BaseException) -> None:
        self.function = function
        self.log = list(log)
        ours = [m for s, c, m in log if s >= 3 and c is not None]  # the FMU's own messages
        errors = ours or [m for s, _, m in log if s >= 3]
        detail = errors[-1] if errors else str(cause)
        super().__init__(f"{function} failed: {detail}")


@dataclass(frozen=True)
class FmuState:
    """An FMU state handle and the simulation time it was taken at [s]."""

    handle: object
    time: float


def _state_time(data: bytes) -> float:
    """Simulation time [s] recorded in serialised ExoPlant FMU state bytes."""
    plant = json.loads(bytes(data).decode("utf-8"))["plant"]
    return float(json.loads(plant)["time"]) if plant else 0.0


class FmuPlantClient:
    """Run ``ExoPlant.fmu`` through fmpy.

    Parameters
    ----------
    fmu : path
        The FMU file.
    parameters : mapping of str to value, optional
        Start values by FMI name (``body_mass``, ``q0[3]``, ``base`` …).
    instance_name : str
    logging_on : bool
        FMI debug logging (pythonfmu forwards messages only when on).
    """

    def __init__(self, fmu: str | Path, parameters: Mapping[str, object] | None = None, *,
                 instance_name: str = "plant", logging_on: bool = True) -> None:
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (
            FMU2Slave,
            defaultCallbacks,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )

        self.log: list[LogRecord] = []
        self._tmp = Path(tempfile.mkdtemp(prefix="exoplant_fmu_"))
        md = read_model_description(str(fmu))
        unzip = extract(str(fmu), unzipdir=str(self._tmp))
        self._vr = {v.name: v.valueReference for v in md.modelVariables}
        names = [v.name for v in VARIABLES]
        self._vr_out = [self._vr[n] for n in names[:N_REAL_OUTPUTS]]
        self._vr_bool = [self._vr[n] for n in ("contact_right", "contact_left", "fallen")]
        self._vr_in = [self._vr[n] for n in indexed("tau", N_JOINTS) + indexed("F_ext", 3)]
        from fmpy.fmi2 import fmi2Boolean, fmi2Real, fmi2ValueReference

        # preallocated ctypes buffers: values move in one FMI call per type
        self._c_vr_out = (fmi2ValueReference * N_REAL_OUTPUTS)(*self._vr_out)
        self._c_vr_bool = (fmi2ValueReference * 3)(*self._vr_bool)
        self._c_vr_in = (fmi2ValueReference * (N_JOINTS + 3))(*self._vr_in)
        self._c_y = (fmi2Real * N_REAL_OUTPUTS)()
        self._c_u = (fmi2Real * (N_JOINTS + 3))()
        self._c_flags = (fmi2Boolean * 3)()
        self._y = np.ctypeslib.as_array(self._c_y)
        self._u = np.ctypeslib.as_array(self._c_u)

        def _logger(component: object, instance: bytes, status: int, category: bytes | None,
                    message: bytes) -> None:
            self.log.append((status, None if category is None else category.decode(),
                             message.decode("utf-8", "replace")))

        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = fmi2CallbackLoggerTYPE(_logger)
        self._callbacks.allocateMemory = defaultCallbacks.allocateMemory
        self._callbacks.freeMemory = defaultCallbacks.freeMemory
        try:  # fmpy's C proxy formats the variadic message before calling _logger
            from ctypes import byref

            from fmpy.logging import addLoggerProxy
            addLoggerProxy(byref(self._callbacks))
        except ImportError:
            pass
        self._fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip,
                              modelIdentifier=md.coSimulation.modelIdentifier,
                              instanceName=instance_name)
        self._instantiated = False
        self.time = 0.0
        # fmpy's ctypes prototypes of the per-step functions, called without fmpy's Python
        # dispatch (same library, argument types and status check: > fmi2Warning fails)
        fns = self._fmu._functions
        self._fn_set_real, self._fn_do_step = fns["fmi2SetReal"], fns["fmi2DoStep"]
        self._fn_get_real, self._fn_get_bool = fns["fmi2GetReal"], fns["fmi2GetBoolean"]
        self._f_ext_zero = True  # the input buffer's F_ext part is (0, 0, 0)
        try:
            self._call("fmi2Instantiate", self._fmu.instantiate, callbacks=self._callbacks,
                       loggingOn=logging_on)
            self._instantiated = True
            self._comp = self._fmu.component
            self._call("fmi2SetupExperiment", self._fmu.setupExperiment, startTime=0.0)
            self.set_parameters(parameters or {})
            self._call("fmi2EnterInitializationMode", self._fmu.enterInitializationMode)
            self._call("fmi2ExitInitializationMode", self._fmu.exitInitializationMode)
        except BaseException:
            self.close()
            raise

    def _call(self, name: str, func, *args, **kwargs):
        try:
            return func(*args, **kwargs)
        except Exception as exc:  # fmpy raises FMICallException
            raise FmuCallError(name, self.log, exc) from exc

    # ------------------------------------------------------------------ values
    def set_parameters(self, parameters: Mapping[str, object]) -> None:
        """Set start values by FMI name (before initialisation)."""
        for name, value in parameters.items():
            vr = [self._vr[name]]
            if isinstance(value, str):
                self._call("fmi2SetString", self._fmu.setString, vr, [value])
            elif isinstance(value, (int, np.integer)) and not isinstance(value, bool) \
                    and name == "stair_count":
                self._call("fmi2SetInteger", self._fmu.setInteger, vr, [int(value)])
            else:
                self._call("fmi2SetReal", self._fmu.setReal, vr, [float(value)])

    def _failed(self, name: str, status: int) -> FmuCallError:
        """The error for FMI function ``name`` that returned ``status`` (> fmi2Warning)."""
        from fmpy.fmi1 import FMICallException

        return FmuCallError(name, self.log, FMICallException(function=name, status=status))

    def set_inputs(self, tau: ArrayLike, f_ext: ArrayLike = _NO_FORCE) -> None:
        """Set ``tau[1..10]`` [N·m] and ``F_ext[1..3]`` [N] in one fmi2SetReal."""
        self._u[:N_JOINTS] = tau
        if f_ext is not _NO_FORCE or not self._f_ext_zero:
            self._u[N_JOINTS:] = f_ext
            self._f_ext_zero = f_ext is _NO_FORCE
        status = self._fn_set_real(self._comp, self._c_vr_in, N_JOINTS + 3, self._c_u)
        if status > 1:
            raise self._failed("fmi2SetReal", status)

    def do_step(self, t: float, h: float) -> None:
        """fmi2DoStep from ``t`` [s] over ``h`` [s]."""
        status = self._fn_do_step(self._comp, t, h, 1)
        if status > 1:
            raise self._failed("fmi2DoStep", status)
        self.time = t + h

    def get_outputs(self) -> tuple[NDArray[np.float64], list[bool]]:
        """The 62 real outputs (REAL_OUTPUTS order) and the 3 flags, one call per type."""
        status = self._fn_get_real(self._comp, self._c_vr_out, N_REAL_OUTPUTS, self._c_y)
        if status > 1:
            raise self._failed("fmi2GetReal", status)
        status = self._fn_get_bool(self._comp, self._c_vr_bool, 3, self._c_flags)
        if status > 1:
            raise self._failed("fmi2GetBoolean", status)
        return self._y.copy(), [b != 0 for b in self._c_flags]

    def get_real(self, names: list[str]) -> list[float]:
        """Real values by FMI name."""
        return self._call("fmi2GetReal", self._fmu.getReal, [self._vr[n] for n in names])

    # ------------------------------------------------------------------ state
    def get_state(self) -> FmuState:
        """fmi2GetFMUstate, with the client's time (free with :meth:`free_state`)."""
        return FmuState(self._call("fmi2GetFMUstate", self._fmu.getFMUState), self.time)

    def set_state(self, state: FmuState) -> None:
        """fmi2SetFMUstate; the client's time becomes the state's."""
        self._call("fmi2SetFMUstate", self._fmu.setFMUState, state.handle)
        self.time = state.time

    def free_state(self, state: FmuState) -> None:
        """fmi2FreeFMUstate."""
        self._call("fmi2FreeFMUstate", self._fmu.freeFMUState, state.handle)

    def serialize_state(self) -> bytes:
        """Current FMU state as bytes (get, serialise, free)."""
        state = self.get_state()
        data = self._call("fmi2SerializeFMUstate", self._fmu.serializeFMUstate, state.handle)
        self.free_state(state)
        return bytes(data)

    def deserialize_state(self, data: bytes) -> None:
        """Set the FMU state from bytes (deserialise, set, free); time from the state."""
        handle = self._call("fmi2DeSerializeFMUstate", self._fmu.deSerializeFMUstate,
                            bytes(data))
        state = FmuState(handle, _state_time(data))
        self.set_state(state)
        self.free_state(state)

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        """Terminate and free the instance, delete the unpacked FMU (idempotent)."""
        if self._instantiated:
            self._instantiated = False
            try:
                self._fmu.terminate()
            except Exception:  # noqa: BLE001 - terminate after an error may fail too
                pass
            self._fmu.freeInstance()
        shutil.rmtree(self._tmp, ignore_errors=True)

    def __enter__(self) -> FmuPlantClient:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

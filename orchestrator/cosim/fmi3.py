"""The FMI 3.0 Co-Simulation host client: the twin of :mod:`orchestrator.cosim.fmi2`.

fmpy loads the shared library (:class:`fmpy.fmi3.FMU3Slave`, for the platform rules:
``binaries/<arch>-<os>/<model_identifier>.<ext>``); the calls then go through ctypes
prototypes declared here on fresh function pointers of that library, one ctypes call each.
Every status passes through :meth:`FMI3Instance._check` (the same rule and the same
:class:`~orchestrator.cosim.errors.FMIStatusError` as FMI 2): anything but ``fmi3OK`` /
``fmi3Warning`` raises; only :meth:`FMI3Instance.do_step` turns ``fmi3Discard`` (or
``terminateSimulation``) into ``False``.

What differs from FMI 2 is kept here: instantiation takes a resource *path* and no
``fmi2SetupExperiment`` exists (start and stop time go to ``fmi3EnterInitializationMode``);
get/set calls carry the number of values (arrays); ``fmi3DoStep`` reports an early return
and the last successful time (:attr:`FMI3Instance.last_step`).
"""

from __future__ import annotations

import ctypes
import os
from ctypes import (
    POINTER,
    c_bool,
    c_char_p,
    c_double,
    c_float,
    c_int,
    c_int8,
    c_int16,
    c_int32,
    c_int64,
    c_size_t,
    c_uint,
    c_uint8,
    c_uint16,
    c_uint32,
    c_uint64,
    c_void_p,
)
from typing import Any, ClassVar, NamedTuple

from fmpy.fmi3 import FMU3Slave, fmi3IntermediateUpdateCallback, fmi3LogMessageCallback

from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.fmi_client import FMIClient, state_prototypes

__all__ = ["CTYPES", "FMI3Instance", "StepOutcome"]

_DISCARD = 2

CTYPES: dict[str, Any] = {
    "Float64": c_double, "Float32": c_float, "Int8": c_int8, "UInt8": c_uint8,
    "Int16": c_int16, "UInt16": c_uint16, "Int32": c_int32, "UInt32": c_uint32,
    "Int64": c_int64, "UInt64": c_uint64, "Boolean": c_bool, "String": c_char_p}
"""ctypes element type of an FMI 3.0 value array, by the type in the function names."""

_VR = POINTER(c_uint)
_PROTOTYPES: dict[str, tuple[Any, list[Any]]] = {
    "fmi3InstantiateCoSimulation": (c_void_p, [
        c_char_p, c_char_p, c_char_p, c_bool, c_bool, c_bool, c_bool, _VR, c_size_t,
        c_void_p, fmi3LogMessageCallback, fmi3IntermediateUpdateCallback]),
    "fmi3FreeInstance": (None, [c_void_p]),
    "fmi3EnterInitializationMode": (c_int, [c_void_p, c_bool, c_double, c_double, c_bool,
                                            c_double]),
    "fmi3ExitInitializationMode": (c_int, [c_void_p]),
    "fmi3Terminate": (c_int, [c_void_p]),
    "fmi3DoStep": (c_int, [c_void_p, c_double, c_double, c_bool, POINTER(c_bool),
                           POINTER(c_bool), POINTER(c_bool), POINTER(c_double)]),
    **{f"fmi3{op}{kind}": (c_int, [c_void_p, _VR, c_size_t, POINTER(ctype), c_size_t])
       for kind, ctype in CTYPES.items() for op in ("Get", "Set")},
}


class StepOutcome(NamedTuple):
    """What the last ``fmi3DoStep`` reported besides its status."""

    event_handling_needed: bool
    terminate_simulation: bool
    early_return: bool
    last_successful_time: float


class FMI3Instance(FMIClient):
    """A loaded FMI 3.0 Co-Simulation library and (after :meth:`instantiate`) its instance.

    The same interface as :class:`~orchestrator.cosim.fmi2.FMI2Instance` (parameters,
    attributes, states, errors); ``guid`` is the ``instantiationToken``.

    Attributes
    ----------
    last_step : StepOutcome or None
        The flags of the last :meth:`do_step`.
    end_reason : str or None
        Why the last :meth:`do_step` returned ``False`` (discard or ``terminateSimulation``).
    """

    PREFIX = "fmi3"
    CTYPES = CTYPES
    N_VALUES = True  # get/set calls carry the number of values
    NAMES: ClassVar[dict[str, str]] = {
        "terminate": "fmi3Terminate", "free": "fmi3FreeInstance",
        "get_state": "fmi3GetFMUState", "set_state": "fmi3SetFMUState",
        "free_state": "fmi3FreeFMUState", "state_size": "fmi3SerializedFMUStateSize",
        "serialize": "fmi3SerializeFMUState", "deserialize": "fmi3DeserializeFMUState"}

    def __init__(self, name: str, unzip_dir: str, *, guid: str, model_identifier: str) -> None:
        super().__init__(name, guid)
        self.last_step: StepOutcome | None = None
        self.end_reason: str | None = None
        self._start: tuple[float, float | None] = (0.0, None)
        dll = self._open(FMU3Slave, unzip_dir, model_identifier)
        self._bind(dll, {**_PROTOTYPES, **state_prototypes(self.NAMES)},
                   lambda f: "FMUState" in f or "Get" in f or "Set" in f)
        self._do_step = self._fn["fmi3DoStep"]
        self._flags = (c_bool(), c_bool(), c_bool(), c_double())
        self._flag_refs = tuple(ctypes.byref(f) for f in self._flags)

        def logger(env: object, status: int, category: bytes | None,
                   message: bytes | None) -> None:
            self._log(status, category, message)

        self._logger = fmi3LogMessageCallback(logger)
        self._intermediate = fmi3IntermediateUpdateCallback()  # NULL: none used

    def unload(self) -> None:
        """Unload the library, except after ``fmi3Fatal``: the instance may not be freed
        then (FMI 3), and unloading pythonfmu3 0.3.4's library under a live instance was seen
        to crash the process (every few fatal runs); the library then stays loaded."""
        if self.leaked_instance or self.state == "fatal":
            self._library = None
            return
        super().unload()

    # ------------------------------------------------------------------ lifecycle
    def instantiate(self, resource_dir: str, *, logging_on: bool = True) -> None:
        """``fmi3InstantiateCoSimulation``, invisible, without event mode or early return.

        Parameters
        ----------
        resource_dir : str
            The extracted ``resources`` directory (a path; FMI 3 adds the separator).

        Raises
        ------
        ComponentError
            The FMU returned NULL (the message quotes its last log record).
        """
        path = os.path.join(resource_dir, "")
        self._component = self._fn["fmi3InstantiateCoSimulation"](
            self.name.encode(), self.guid.encode(), path.encode(), False, bool(logging_on),
            False, False, None, 0, None, self._logger, self._intermediate)
        if not self._component:
            last = f" (FMU log: {self.log[-1]})" if self.log else ""
            raise ComponentError(self.name, f"fmi3InstantiateCoSimulation failed{last}")
        self.state = "instantiated"

    def setup_experiment(self, t0: float, t_stop: float | None) -> None:
        """Remember the start ``t0`` [s] and stop time [s] for Initialization Mode (FMI 3
        has no ``fmi2SetupExperiment``)."""
        self._start = (float(t0), None if t_stop is None else float(t_stop))

    def initialize(self) -> None:
        """Enter (with the start and stop time) and exit Initialization Mode."""
        t0, t_stop = self._start
        self.call("fmi3EnterInitializationMode", False, 0.0, t0, t_stop is not None,
                  0.0 if t_stop is None else t_stop)
        self.call("fmi3ExitInitializationMode")
        self.state = "initialized"

    def do_step(self, t: float, h: float) -> bool:
        """``fmi3DoStep(t, h)`` [s]; ``False`` on ``fmi3Discard`` or ``terminateSimulation``."""
        self.time = t
        status = self._do_step(self._component, t, h, True, *self._flag_refs)
        ehn, term, early, last = self._flags
        self.last_step = StepOutcome(ehn.value, term.value, early.value, last.value)
        if status == _DISCARD:
            self.end_reason = "fmi3DoStep returned fmi3Discard"
            return False
        self._check("fmi3DoStep", status)
        if term.value:
            self.end_reason = "fmi3DoStep asked to terminate the simulation"
        return not term.value

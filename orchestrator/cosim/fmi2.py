"""The FMI 2.0 Co-Simulation host client: one library, one instance, one status check.

fmpy loads the shared library (:class:`fmpy.fmi2.FMU2Slave`, its public constructor, for
the platform rules of finding and loading it); the calls then go through ctypes prototypes
declared here on fresh function pointers of that library (``dll[name]``), not through
fmpy's Python wrappers nor its internal function table, so they cost one ctypes call each
and do not depend on how a given fmpy version builds its own. Every status passes through
:meth:`FMI2Instance._check` (:class:`~orchestrator.cosim.fmi_client.FMIClient`, shared with
the FMI 3.0 client): anything but ``fmi2OK``/``fmi2Warning`` raises
:class:`~orchestrator.cosim.errors.FMIStatusError` with the instance, function, status, time
and the FMU's last log records; only :meth:`FMI2Instance.do_step` turns ``fmi2Discard``
into ``False``.
"""

from __future__ import annotations

import ctypes
from ctypes import POINTER, c_char_p, c_double, c_int, c_size_t, c_uint, c_void_p
from typing import Any, ClassVar

from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.fmi_client import FMIClient, state_prototypes

__all__ = ["CTYPES", "FMI2Instance"]

_DISCARD = 2

CTYPES = {"Real": c_double, "Integer": c_int, "Boolean": c_int, "String": c_char_p}
"""ctypes element type of an FMI 2.0 value array, by the type in the function names."""

_VR = POINTER(c_uint)
_PROTOTYPES: dict[str, tuple[Any, list[Any]]] = {
    "fmi2Instantiate": (c_void_p, [c_char_p, c_int, c_char_p, c_char_p,
                                   POINTER(fmi2CallbackFunctions), c_int, c_int]),
    "fmi2FreeInstance": (None, [c_void_p]),
    "fmi2SetupExperiment": (c_int, [c_void_p, c_int, c_double, c_double, c_int, c_double]),
    "fmi2EnterInitializationMode": (c_int, [c_void_p]),
    "fmi2ExitInitializationMode": (c_int, [c_void_p]),
    "fmi2Terminate": (c_int, [c_void_p]),
    "fmi2DoStep": (c_int, [c_void_p, c_double, c_double, c_int]),
    **{f"fmi2{op}{kind}": (c_int, [c_void_p, _VR, c_size_t, POINTER(ctype)])
       for kind, ctype in CTYPES.items() for op in ("Get", "Set")},
}


class FMI2Instance(FMIClient):
    """A loaded FMI 2.0 Co-Simulation library and (after :meth:`instantiate`) its instance.

    Parameters
    ----------
    name : str
        Instance name (also in every error).
    unzip_dir : str
        The extracted FMU (``binaries/<platform>/<model_identifier>.<ext>`` inside).
    guid, model_identifier : str
        From the model description.

    Attributes
    ----------
    time : float or None
        Communication time of the call in progress [s], for error messages; ``None``
        before the experiment starts.
    log : deque of LogRecord
        The FMU's last log records, most recent last.
    state : str
        ``loaded`` → ``instantiated`` → ``initialized`` → ``terminated``, or ``failed``
        (after ``fmi2Error``) / ``fatal`` (after ``fmi2Fatal``), then ``freed``.

    Raises
    ------
    ComponentError
        The library cannot be loaded or lacks an FMI 2.0 function.
    """

    PREFIX = "fmi2"
    CTYPES = CTYPES
    N_VALUES = False  # get/set calls carry no separate number of values
    NAMES: ClassVar[dict[str, str]] = {"terminate": "fmi2Terminate", "free": "fmi2FreeInstance",
        "get_state": "fmi2GetFMUstate", "set_state": "fmi2SetFMUstate",
        "free_state": "fmi2FreeFMUstate", "state_size": "fmi2SerializedFMUstateSize",
        "serialize": "fmi2SerializeFMUstate", "deserialize": "fmi2DeSerializeFMUstate"}

    def __init__(self, name: str, unzip_dir: str, *, guid: str, model_identifier: str) -> None:
        super().__init__(name, guid)
        dll = self._open(FMU2Slave, unzip_dir, model_identifier)
        self._bind(dll, {**_PROTOTYPES, **state_prototypes(self.NAMES)},
                   lambda f: "FMUstate" in f)  # FMU states are optional
        self._do_step = self._fn["fmi2DoStep"]
        self._callbacks = self._make_callbacks()

    def _make_callbacks(self) -> fmi2CallbackFunctions:
        def logger(env: object, instance: bytes | None, status: int, category: bytes | None,
                   message: bytes | None) -> None:
            self._log(status, category, message)

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:
            from fmpy.logging import addLoggerProxy  # formats the variadic message in C
            addLoggerProxy(ctypes.byref(cb))
        except (ImportError, OSError, AttributeError):
            pass
        return cb

    # ------------------------------------------------------------------ lifecycle
    def instantiate(self, resource_uri: str, *, logging_on: bool = True) -> None:
        """``fmi2Instantiate`` as a Co-Simulation slave, invisible.

        Raises
        ------
        ComponentError
            The FMU returned NULL (the message quotes its last log record).
        """
        self._component = self._fn["fmi2Instantiate"](
            self.name.encode(), 1, self.guid.encode(), resource_uri.encode(),
            ctypes.byref(self._callbacks), 0, int(logging_on))
        if not self._component:
            last = f" (FMU log: {self.log[-1]})" if self.log else ""
            raise ComponentError(self.name, f"fmi2Instantiate failed{last}")
        self.state = "instantiated"

    def setup_experiment(self, t0: float, t_stop: float | None) -> None:
        """``fmi2SetupExperiment`` without tolerance, from ``t0`` [s] to ``t_stop`` [s]."""
        self.call("fmi2SetupExperiment", 0, 0.0, float(t0),
                  0 if t_stop is None else 1, 0.0 if t_stop is None else float(t_stop))

    def initialize(self) -> None:
        """Enter and exit Initialization Mode."""
        self.call("fmi2EnterInitializationMode")
        self.call("fmi2ExitInitializationMode")
        self.state = "initialized"

    def do_step(self, t: float, h: float) -> bool:
        """``fmi2DoStep(t, h)`` [s]; ``False`` on ``fmi2Discard``."""
        self.time = t
        status = self._do_step(self._component, t, h, 1)
        if status == _DISCARD:
            return False
        self._check("fmi2DoStep", status)
        return True

"""What the FMI 2.0 and FMI 3.0 host clients share: the status check, the lifecycle ends
and the FMU-state calls, written once over each version's function names.

:class:`FMIClient` is the base of :class:`~orchestrator.cosim.fmi2.FMI2Instance` and
:class:`~orchestrator.cosim.fmi3.FMI3Instance`; a subclass loads the library, fills
``_fn`` (function name -> ctypes function) and names its functions in ``NAMES``.
"""

from __future__ import annotations

import ctypes
import os
from collections import deque
from collections.abc import Callable, Mapping
from ctypes import POINTER, c_char, c_int, c_size_t, c_void_p
from typing import Any, ClassVar

from orchestrator.cosim.errors import ComponentError, FMIStatusError, LogRecord

__all__ = ["FMIClient", "missing_function", "state_prototypes"]

_WARNING, _ERROR, _FATAL = 1, 3, 4
LOG_LENGTH = 50
"""Log records kept per instance (most recent)."""


def state_prototypes(names: Mapping[str, str]) -> dict[str, tuple[Any, list[Any]]]:
    """The ctypes prototypes ``(restype, argtypes)`` of the six FMU-state functions, by the
    version's names (``NAMES`` of a client: ``get_state`` … ``deserialize``)."""
    return {
        names["get_state"]: (c_int, [c_void_p, POINTER(c_void_p)]),
        names["set_state"]: (c_int, [c_void_p, c_void_p]),
        names["free_state"]: (c_int, [c_void_p, POINTER(c_void_p)]),
        names["state_size"]: (c_int, [c_void_p, c_void_p, POINTER(c_size_t)]),
        names["serialize"]: (c_int, [c_void_p, c_void_p, POINTER(c_char), c_size_t]),
        names["deserialize"]: (c_int, [c_void_p, POINTER(c_char), c_size_t,
                                       POINTER(c_void_p)]),
    }


def missing_function(name: str, function: str) -> Any:
    """A stand-in for an optional function the library lacks: calling it raises
    :class:`ComponentError`."""
    def fail(*args: object) -> int:
        raise ComponentError(name, f"the FMU's library lacks {function}")
    return fail


class FMIClient:
    """Status check, termination, freeing, unloading and FMU states of one FMI instance.

    Class attributes
    ----------------
    NAMES : dict
        The version's function names for ``terminate``, ``free``, ``get_state``,
        ``set_state``, ``free_state``, ``state_size``, ``serialize``, ``deserialize``.

    Attributes
    ----------
    name : str
        Instance name (also in every error).
    time : float or None
        Communication time of the call in progress [s], for error messages.
    log : deque of LogRecord
        The FMU's last log records, most recent last.
    state : str
        ``loaded`` → ``instantiated`` → ``initialized`` → ``terminated``, or ``failed``
        (after an FMI error) / ``fatal`` (after a fatal status), then ``freed``.
    leaked_instance : bool
        The instance was not freed (it had returned a fatal status).
    """

    NAMES: ClassVar[dict[str, str]]

    def __init__(self, name: str, guid: str) -> None:
        self.name = name
        self.guid = guid
        self.time: float | None = None
        self.log: deque[LogRecord] = deque(maxlen=LOG_LENGTH)
        self.state = "loaded"
        self.leaked_instance = False
        self._component: int | None = None
        self._library: Any = None
        self._fn: dict[str, Any] = {}

    def _open(self, library: Any, unzip_dir: str, model_identifier: str) -> Any:
        """fmpy's ``library`` class (``FMU2Slave``/``FMU3Slave``) loaded from ``unzip_dir``
        into ``_library``; its ``dll``.

        Raises
        ------
        ComponentError
            The shared library cannot be loaded.
        """
        try:
            self._library = library(guid=self.guid, unzipDirectory=unzip_dir,
                                    modelIdentifier=model_identifier, instanceName=self.name)
        except Exception as exc:  # noqa: BLE001 (fmpy raises bare Exception here)
            raise ComponentError(self.name, f"cannot load the FMU's library: {exc}") from None
        return self._library.dll

    def _bind(self, dll: Any, prototypes: Mapping[str, tuple[Any, list[Any]]],
              optional: Callable[[str], bool]) -> None:
        """Declare ``prototypes`` on fresh function pointers of ``dll`` into ``_fn`` (fmpy's
        own prototypes stay fmpy's); a function the library lacks is a stand-in that raises
        when ``optional(name)``, else the library is unloaded and :class:`ComponentError`
        raised."""
        for function, (restype, argtypes) in prototypes.items():
            try:
                fn = dll[function]
            except AttributeError:
                if not optional(function):
                    self.unload()
                    raise ComponentError(self.name,
                                         f"the FMU's library lacks {function}") from None
                fn = missing_function(self.name, function)
            else:
                fn.restype, fn.argtypes = restype, argtypes
            self._fn[function] = fn

    def _log(self, status: int, category: bytes | None, message: bytes | None) -> None:
        """Keep one log record of the FMU."""
        self.log.append(LogRecord(
            status, None if category is None else category.decode("utf-8", "replace"),
            (message or b"").decode("utf-8", "replace").strip()))

    # ------------------------------------------------------------------ the status check
    def _check(self, function: str, status: int) -> None:
        """Raise :class:`FMIStatusError` unless ``status`` is OK or Warning."""
        if status > _WARNING:
            if status >= _FATAL:
                self.state = "fatal"
            elif status == _ERROR:
                self.state = "failed"
            raise FMIStatusError(self.name, function, status, self.time, tuple(self.log))

    def call(self, function: str, *args: object) -> int:
        """Call FMI function ``function`` on the instance with ``args``; check its status."""
        status = self._fn[function](self._component, *args)
        self._check(function, status)
        return status

    # ------------------------------------------------------------------ lifecycle ends
    def terminate(self) -> None:
        """Terminate, only in a state that allows it."""
        if self.state in ("initialized", "instantiated"):
            self.state = "terminating"
            self.call(self.NAMES["terminate"])
            self.state = "terminated"

    def free_instance(self) -> None:
        """Free the instance (skipped after a fatal status); idempotent."""
        if self._component and self.state != "fatal":
            self._fn[self.NAMES["free"]](self._component)
        elif self._component:
            self.leaked_instance = True  # FMI forbids freeing after a fatal status
        self._component = None
        self.state = "freed"

    def unload(self) -> None:
        """Unload the library (kept when ``EXOCOSIM_KEEP_FMU_LIBRARY=1``); idempotent."""
        library, self._library = self._library, None
        if library is not None and os.environ.get("EXOCOSIM_KEEP_FMU_LIBRARY") != "1":
            library.freeLibrary()

    # ------------------------------------------------------------------ FMU state
    def get_fmu_state(self) -> c_void_p:
        """A new FMU-state handle (free it with :meth:`free_fmu_state`)."""
        state = c_void_p()
        self.call(self.NAMES["get_state"], ctypes.byref(state))
        return state

    def set_fmu_state(self, state: c_void_p) -> None:
        """Restore the FMU state ``state``."""
        self.call(self.NAMES["set_state"], state)

    def free_fmu_state(self, state: c_void_p) -> None:
        """Free the FMU-state handle ``state``."""
        self.call(self.NAMES["free_state"], ctypes.byref(state))

    def serialize_fmu_state(self, state: c_void_p) -> bytes:
        """The bytes of the FMU state ``state`` (its size, then its serialisation)."""
        size = c_size_t()
        self.call(self.NAMES["state_size"], state, ctypes.byref(size))
        data = ctypes.create_string_buffer(size.value)
        self.call(self.NAMES["serialize"], state, data, size)
        return data.raw

    def deserialize_fmu_state(self, data: bytes) -> c_void_p:
        """A new FMU-state handle from bytes."""
        state = c_void_p()
        self.call(self.NAMES["deserialize"], ctypes.create_string_buffer(data, len(data)),
                  len(data), ctypes.byref(state))
        return state

"""An FMI 2.0 Co-Simulation FMU as a master component (fmpy's loader, our own FMI calls).

The archive is checked and extracted by :func:`orchestrator.cosim.fmu_archive.extract_fmu` into a
private ``tempfile.mkdtemp()`` directory that :meth:`FMUComponent.free` removes. The shared
library is loaded with :class:`fmpy.fmi2.FMU2Slave`; the per-step calls then go straight to
its ctypes functions with value-reference and value arrays built once in :meth:`bind`, so one
``fmi2SetReal``/``fmi2GetReal`` call moves all Real values of a step (one call per type).
Every FMI status other than ``fmi2OK``/``fmi2Warning`` raises
:class:`~orchestrator.cosim.errors.FMIStatusError` naming the component, function and time, except
``fmi2Discard`` from ``fmi2DoStep``, which makes :meth:`FMUComponent.do_step` return
``False``. The FMU's log messages are kept (last 50), never printed.
"""

from __future__ import annotations

import ctypes
import os
import shutil
import sys
import tempfile
from collections import deque
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from fmpy.fmi1 import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from orchestrator.cosim.errors import ComponentError, FMIStatusError, status_label
from orchestrator.cosim.fmu_archive import extract_fmu
from orchestrator.cosim.variables import Variable, parse_start

__all__ = ["FMUComponent"]

_OK, _WARNING, _DISCARD, _ERROR, _FATAL = 0, 1, 2, 3, 4
_CTYPE = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Enumeration": ctypes.c_int,
          "Boolean": ctypes.c_int}
_FN_TYPE = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer",
            "Boolean": "Boolean"}


class _Block:
    """Value references and a ctypes buffer for the bound variables of one FMI type."""

    def __init__(self, fmi_type: str, vrs: Sequence[int], index: Sequence[int]) -> None:
        self.fmi_type = fmi_type
        self.n = len(vrs)
        self.vr = (ctypes.c_uint * self.n)(*vrs)
        self.buf = (_CTYPE[fmi_type] * self.n)()
        self.view = np.ctypeslib.as_array(self.buf) if self.n else np.zeros(0)
        self.index = np.asarray(index, dtype=np.intp)  # positions in u or y


class FMUComponent:
    """A co-simulation FMU behind the master's component protocol.

    Parameters
    ----------
    name : str
        Instance name (also used in every error message).
    path : str or os.PathLike
        The ``.fmu`` archive.

    Raises
    ------
    orchestrator.cosim.fmu_archive.FMUArchiveError
        The file is not a safe FMI 2.0 Co-Simulation FMU for this platform.
    ComponentError
        The shared library cannot be loaded.
    """

    in_process = False

    def __init__(self, name: str, path: str | os.PathLike[str]) -> None:
        self.name = name
        self.path = Path(path)
        self.time: float | None = None  # [s] time of the FMI call in progress
        self.log: deque[str] = deque(maxlen=50)
        self._component: int | None = None
        self._state = "loaded"  # loaded → instantiated → initialized → terminated/failed
        self._fmu: FMU2Slave | None = None
        self._dir = tempfile.mkdtemp(prefix="exocosim-fmu-")
        try:
            if not self.path.is_file():
                raise ComponentError(name, f"FMU file {str(self.path)!r} does not exist")
            self.model_description = extract_fmu(self.path, Path(self._dir))
            md = self.model_description
            self._vars = {
                v.name: Variable(name=v.name, causality=v.causality, type=v.type,
                                 value_reference=v.valueReference,
                                 start=parse_start(v.type, v.start),
                                 variability=v.variability or "continuous",
                                 unit=getattr(v, "unit", None))
                for v in md.modelVariables}
            try:
                self._fmu = FMU2Slave(guid=md.guid, unzipDirectory=self._dir,
                                      modelIdentifier=md.coSimulation.modelIdentifier,
                                      instanceName=name)
            except Exception as exc:  # noqa: BLE001 (fmpy raises bare Exception here)
                raise ComponentError(name, f"cannot load the FMU's library: {exc}") from None
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise
        self._f = self._fmu._functions
        self._callbacks = self._make_callbacks()
        self._u_blocks: list[_Block] = []
        self._y_blocks: list[_Block] = []
        self.u = np.zeros(0)
        self.y = np.zeros(0)
        self._u_direct = self._y_direct = False

    # ------------------------------------------------------------------ helpers
    def _make_callbacks(self) -> fmi2CallbackFunctions:
        def logger(env: object, instance: bytes | None, status: int, category: bytes | None,
                   message: bytes | None) -> None:
            text = (message or b"").decode("utf-8", "replace").strip()
            self.log.append(f"[{status_label(status)}] {text}")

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

    def _check(self, function: str, status: int) -> None:
        if status > _WARNING:
            self._state = "fatal" if status >= _FATAL else (
                "failed" if status == _ERROR else self._state)
            raise FMIStatusError(self.name, function, status, self.time, tuple(self.log))

    def _call(self, function: str, *args: object) -> int:
        status = self._f[function](self._component, *args)
        self._check(function, status)
        return status

    @property
    def variables(self) -> Mapping[str, Variable]:
        """All model variables by name."""
        return self._vars

    # ------------------------------------------------------------------ protocol
    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Build one value-reference array per FMI type for the bound inputs and outputs."""
        self._u_blocks = self._blocks(inputs)
        self._y_blocks = self._blocks(outputs)
        self._u_direct = len(self._u_blocks) == 1 and self._u_blocks[0].fmi_type == "Real"
        self._y_direct = len(self._y_blocks) == 1 and self._y_blocks[0].fmi_type == "Real"
        self.u = self._u_blocks[0].view if self._u_direct else np.zeros(len(inputs))
        self.y = self._y_blocks[0].view if self._y_direct else np.zeros(len(outputs))
        for n in inputs:
            start = self._vars[n].start
            if isinstance(start, (int, float)):
                self.u[list(inputs).index(n)] = float(start)

    def _blocks(self, names: Sequence[str]) -> list[_Block]:
        groups: dict[str, tuple[list[int], list[int]]] = {}
        for i, n in enumerate(names):
            var = self._vars[n]
            kind = _FN_TYPE.get(var.type)
            if kind is None:
                raise ComponentError(self.name, f"variable {n!r} of type {var.type} cannot "
                                                "be exchanged by the master")
            vrs, idx = groups.setdefault(kind, ([], []))
            vrs.append(var.value_reference)
            idx.append(i)
        return [_Block(kind, vrs, idx) for kind, (vrs, idx) in groups.items()]

    def setup(self, t0: float, t_stop: float | None) -> None:
        """Instantiate the FMU and call ``fmi2SetupExperiment`` (start ``t0`` [s])."""
        md = self.model_description
        resources = Path(self._dir, "resources").as_uri().encode()
        self.time = None
        self._component = self._f["fmi2Instantiate"](
            self.name.encode(), 1, md.guid.encode(), resources,
            ctypes.byref(self._callbacks), 0, 1)
        if not self._component:
            last = f" (FMU log: {self.log[-1]})" if self.log else ""
            raise ComponentError(self.name, f"fmi2Instantiate failed{last}")
        self._state = "instantiated"
        self._call("fmi2SetupExperiment", 0, 0.0, float(t0),
                   0 if t_stop is None else 1, 0.0 if t_stop is None else float(t_stop))
        self.time = t0

    def set_start(self, values: Mapping[str, object]) -> None:
        """Set parameters and start values by name, converting to each variable's type.

        Raises
        ------
        ComponentError
            A name is unknown, a constant, or its value does not fit the type.
        """
        for n, value in values.items():
            var = self._vars.get(n)
            if var is None:
                raise ComponentError(self.name, f"has no variable named {n!r}")
            if var.variability == "constant" or var.causality == "independent":
                raise ComponentError(self.name, f"variable {n!r} cannot be set "
                                                f"({var.causality}, {var.variability})")
            vr = (ctypes.c_uint * 1)(var.value_reference)
            try:
                if var.type == "Real":
                    self._call("fmi2SetReal", vr, 1, (ctypes.c_double * 1)(float(value)))
                elif var.type in ("Integer", "Enumeration"):
                    self._call("fmi2SetInteger", vr, 1, (ctypes.c_int * 1)(_as_int(value)))
                elif var.type == "Boolean":
                    self._call("fmi2SetBoolean", vr, 1, (ctypes.c_int * 1)(_as_bool(value)))
                else:
                    self._call("fmi2SetString", vr, 1,
                               (ctypes.c_char_p * 1)(str(value).encode()))
            except (TypeError, ValueError) as exc:
                if isinstance(exc, FMIStatusError):
                    raise
                raise ComponentError(self.name, f"bad value {value!r} for {var.type} "
                                                f"variable {n!r}") from None

    def initialize(self) -> None:
        """Enter and exit initialisation mode."""
        self._call("fmi2EnterInitializationMode")
        self._call("fmi2ExitInitializationMode")
        self._state = "initialized"

    def write_inputs(self) -> None:
        """Push ``u`` with one ``fmi2Set<Type>`` call per type."""
        if self._u_direct:
            b = self._u_blocks[0]
            self._check("fmi2SetReal", self._f["fmi2SetReal"](self._component, b.vr, b.n, b.buf))
            return
        for b in self._u_blocks:
            if b.fmi_type == "Real":
                b.view[:] = self.u[b.index]
            else:
                b.view[:] = np.rint(self.u[b.index]).astype(np.int64)
            fn = f"fmi2Set{b.fmi_type}"
            self._check(fn, self._f[fn](self._component, b.vr, b.n, b.buf))

    def do_step(self, t: float, h: float) -> bool:
        """``fmi2DoStep(t, h)``; ``False`` on ``fmi2Discard``."""
        self.time = t
        status = self._f["fmi2DoStep"](self._component, t, h, 1)
        if status == _DISCARD:
            return False
        self._check("fmi2DoStep", status)
        return True

    def read_outputs(self) -> None:
        """Refresh ``y`` with one ``fmi2Get<Type>`` call per type."""
        if self._y_direct:
            b = self._y_blocks[0]
            self._check("fmi2GetReal", self._f["fmi2GetReal"](self._component, b.vr, b.n, b.buf))
            return
        for b in self._y_blocks:
            fn = f"fmi2Get{b.fmi_type}"
            self._check(fn, self._f[fn](self._component, b.vr, b.n, b.buf))
            self.y[b.index] = b.view

    def terminate(self) -> None:
        """``fmi2Terminate`` (only in a state that allows it)."""
        if self._state in ("initialized", "instantiated"):
            self._state = "terminating"
            self._call("fmi2Terminate")
            self._state = "terminated"

    def free(self) -> None:
        """``fmi2FreeInstance`` (skipped after ``fmi2Fatal``), unload and delete the files."""
        try:
            if self._component and self._state != "fatal":
                self._f["fmi2FreeInstance"](self._component)
            self._component = None
            self._state = "freed"
        finally:
            fmu, self._fmu = self._fmu, None
            if fmu is not None and os.environ.get("EXOCOSIM_KEEP_FMU_LIBRARY") != "1":
                fmu.freeLibrary()
            shutil.rmtree(self._dir, ignore_errors=True)
            # pythonfmu puts resources/ first on sys.path at every instantiation, never
            # removing it: drop import paths into the deleted files
            resources = os.path.join(self._dir, "resources")
            sys.path[:] = [p for p in sys.path if p != resources]


def _as_int(value: object) -> int:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, float) and value.is_integer():
        return int(value)
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        return int(value.strip())
    raise ValueError(value)


def _as_bool(value: object) -> int:
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (int, float)) and value in (0, 1):
        return int(value)
    if isinstance(value, str) and value.strip().lower() in ("true", "false", "1", "0"):
        return int(value.strip().lower() in ("true", "1"))
    raise ValueError(value)

"""An FMI 2.0 Co-Simulation FMU as a master component.

The archive is checked and extracted by :func:`orchestrator.cosim.fmu_archive.extract_fmu`
into a private ``tempfile.mkdtemp()`` directory that :meth:`FMUComponent.free` removes.
Every FMI call goes through :class:`~orchestrator.cosim.fmi2.FMI2Instance` (the one FMI
client and its one status check; see there for the errors). :meth:`FMUComponent.bind`
builds, per FMI type, one value-reference array and one ctypes buffer, so one
``fmi2SetReal``/``fmi2GetReal`` call moves all Real values of a step; when every bound value
is Real, ``u`` and ``y`` are views of those buffers (no copies). The FMU's last log records
are kept (:attr:`FMUComponent.log`), never printed.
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
from types import TracebackType
from typing import Self

import numpy as np

from orchestrator.cosim.errors import ComponentError, FMIStatusError, LogRecord
from orchestrator.cosim.fmi2 import CTYPES, FMI2Instance
from orchestrator.cosim.fmu_archive import extract_fmu
from orchestrator.cosim.variables import Variable, parse_start

__all__ = ["FMUComponent"]

_FN_TYPE = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer",
            "Boolean": "Boolean"}


class _Block:
    """Value references and a ctypes buffer for the bound variables of one FMI type."""

    def __init__(self, kind: str, vrs: Sequence[int], index: Sequence[int]) -> None:
        self.kind = kind
        self.n = len(vrs)
        self.vr = (ctypes.c_uint * self.n)(*vrs)
        self.buf = (CTYPES[kind] * self.n)()
        self.view = np.ctypeslib.as_array(self.buf) if self.n else np.zeros(0)
        self.index = np.asarray(index, dtype=np.intp)  # positions in u or y
        self.set_fn, self.get_fn = f"fmi2Set{kind}", f"fmi2Get{kind}"


class FMUComponent:
    """A co-simulation FMU behind the master's component protocol.

    Also a small FMI host on its own (``with FMUComponent(…) as c:`` frees it): after
    ``bind``, ``setup``, ``set_start``, ``initialize``, set ``u``, then ``write_inputs``,
    ``do_step``, ``read_outputs`` and read ``y``; FMU states through :attr:`fmi`.

    Parameters
    ----------
    name : str
        Instance name (also used in every error message).
    path : str or os.PathLike
        The ``.fmu`` archive.
    logging_on : bool
        ``loggingOn`` of ``fmi2Instantiate`` (pythonfmu forwards messages only when on).

    Attributes
    ----------
    fmi : FMI2Instance
        The FMI client of this FMU (state get/set/serialise, raw calls).

    Raises
    ------
    orchestrator.cosim.fmu_archive.FMUArchiveError
        The file is not a safe FMI 2.0 Co-Simulation FMU for this platform.
    ComponentError
        The shared library cannot be loaded.
    """

    in_process = False

    def __init__(self, name: str, path: str | os.PathLike[str], *,
                 logging_on: bool = True) -> None:
        self.name = name
        self.path = Path(path)
        self._logging_on = logging_on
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
            self.fmi = FMI2Instance(name, self._dir, guid=md.guid,
                                    model_identifier=md.coSimulation.modelIdentifier)
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise
        self._call = self.fmi.call
        self._u_blocks: list[_Block] = []
        self._y_blocks: list[_Block] = []
        self.u = np.zeros(0)
        self.y = np.zeros(0)
        self._u_direct = self._y_direct = False

    @property
    def variables(self) -> Mapping[str, Variable]:
        """All model variables by name."""
        return self._vars

    @property
    def log(self) -> deque[LogRecord]:
        """The FMU's last log records, most recent last."""
        return self.fmi.log

    # ------------------------------------------------------------------ protocol
    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Build one value-reference array per FMI type for the bound inputs and outputs."""
        self._u_blocks = self._blocks(inputs)
        self._y_blocks = self._blocks(outputs)
        self._u_direct = len(self._u_blocks) == 1 and self._u_blocks[0].kind == "Real"
        self._y_direct = len(self._y_blocks) == 1 and self._y_blocks[0].kind == "Real"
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
        self.fmi.time = None
        self.fmi.instantiate(Path(self._dir, "resources").as_uri(), logging_on=self._logging_on)
        self.fmi.setup_experiment(t0, t_stop)
        self.fmi.time = t0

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
        self.fmi.initialize()

    def write_inputs(self) -> None:
        """Push ``u`` with one ``fmi2Set<Type>`` call per type."""
        for b in self._u_blocks:
            if not self._u_direct:
                b.view[:] = (self.u[b.index] if b.kind == "Real"
                             else np.rint(self.u[b.index]).astype(np.int64))
            self._call(b.set_fn, b.vr, b.n, b.buf)

    def do_step(self, t: float, h: float) -> bool:
        """``fmi2DoStep(t, h)``; ``False`` on ``fmi2Discard``."""
        return self.fmi.do_step(t, h)

    def read_outputs(self) -> None:
        """Refresh ``y`` with one ``fmi2Get<Type>`` call per type."""
        for b in self._y_blocks:
            self._call(b.get_fn, b.vr, b.n, b.buf)
            if not self._y_direct:
                self.y[b.index] = b.view

    def terminate(self) -> None:
        """``fmi2Terminate`` (only in a state that allows it)."""
        self.fmi.terminate()

    def free(self) -> None:
        """``fmi2FreeInstance`` (skipped after ``fmi2Fatal``), unload and delete the files."""
        try:
            self.fmi.free_instance()
        finally:
            self.fmi.unload()
            shutil.rmtree(self._dir, ignore_errors=True)
            # pythonfmu puts resources/ first on sys.path at every instantiation, never
            # removing it: drop import paths into the deleted files
            resources = os.path.join(self._dir, "resources")
            sys.path[:] = [p for p in sys.path if p != resources]

    def __enter__(self) -> Self:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        """Terminate after a clean block, then free in any case."""
        try:
            if exc_type is None:
                self.terminate()
        finally:
            self.free()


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

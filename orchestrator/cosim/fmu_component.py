"""An FMI 2.0 or FMI 3.0 Co-Simulation FMU as a master component.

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

from orchestrator.cosim.errors import ComponentError, LogRecord
from orchestrator.cosim.fmi2 import FMI2Instance
from orchestrator.cosim.fmi3 import FMI3Instance
from orchestrator.cosim.fmu_archive import extract_fmu
from orchestrator.cosim.fmu_layout import Block, blocks, layout
from orchestrator.cosim.variables import Variable

__all__ = ["FMUComponent"]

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
        The file is not a safe FMI 2.0 or 3.0 Co-Simulation FMU for this platform.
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
            self.fmi_version = 3 if str(md.fmiVersion).startswith("3") else 2
            self._vars, self._elements = layout(md)
            self._names = {e.vr: n for n, e in reversed(self._elements.items())}  # first
            client = FMI3Instance if self.fmi_version == 3 else FMI2Instance
            self.fmi: FMI2Instance | FMI3Instance = client(
                name, self._dir, guid=md.guid, model_identifier=md.coSimulation.modelIdentifier)
        except BaseException:
            shutil.rmtree(self._dir, ignore_errors=True)
            raise
        self._call = self.fmi.call
        self._u_blocks: list[Block] = []
        self._y_blocks: list[Block] = []
        self._held: dict[int, list[object]] = {}  # FMI 3: last values set, by array vr
        self.u = np.zeros(0)
        self.y = np.zeros(0)
        self._u_direct = self._y_direct = False

    @property
    def variables(self) -> Mapping[str, Variable]:
        """All model variables by name."""
        return self._vars

    @property
    def end_reason(self) -> str | None:
        """Why the last ``do_step`` returned ``False``, in the FMI version's words (FMI 3:
        discard or ``terminateSimulation``); None for FMI 2 (always a discard)."""
        return getattr(self.fmi, "end_reason", None)

    @property
    def log(self) -> deque[LogRecord]:
        """The FMU's last log records, most recent last."""
        return self.fmi.log

    # ------------------------------------------------------------------ protocol
    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Build one value-reference array per FMI type for the bound inputs and outputs."""
        self._u_blocks = blocks(self.fmi, inputs, self._vars, self._elements, self.name)
        self._y_blocks = blocks(self.fmi, outputs, self._vars, self._elements, self.name)
        self._u_direct = len(self._u_blocks) == 1 and self._u_blocks[0].real \
            and self._u_blocks[0].whole
        self._y_direct = len(self._y_blocks) == 1 and self._y_blocks[0].real \
            and self._y_blocks[0].whole
        self.u = self._u_blocks[0].view if self._u_direct else np.zeros(len(inputs))
        self.y = self._y_blocks[0].view if self._y_direct else np.zeros(len(outputs))
        for n in inputs:
            start = self._vars[n].start
            if isinstance(start, (int, float)):
                self.u[list(inputs).index(n)] = float(start)
        self._fill_inputs()

    def setup(self, t0: float, t_stop: float | None) -> None:
        """Instantiate the FMU and set up the experiment (start ``t0`` [s])."""
        self.fmi.time = None
        resources = Path(self._dir, "resources")
        self.fmi.instantiate(str(resources) if self.fmi_version == 3 else resources.as_uri(),
                             logging_on=self._logging_on)
        self.fmi.setup_experiment(t0, t_stop)
        self.fmi.time = t0

    def set_start(self, values: Mapping[str, object]) -> None:
        """Set parameters and start values by name, converting to each variable's type.

        Raises
        ------
        ComponentError
            A name is unknown, a constant, or its value does not fit the type.
        """
        touched: dict[int, tuple[str, list[object]]] = {}
        for n, value in values.items():
            var = self._vars.get(n)
            if var is None:
                raise ComponentError(self.name, f"has no variable named {n!r}")
            if var.variability == "constant" or var.causality == "independent":
                raise ComponentError(self.name, f"variable {n!r} cannot be set "
                                                f"({var.causality}, {var.variability})")
            e = self._elements[n]
            if e.fn_type is None:
                raise ComponentError(self.name, f"variable {n!r} of type {var.type} cannot "
                                                "be set")
            try:
                converted = _CONVERT[var.type](value)
            except (TypeError, ValueError, KeyError):
                raise ComponentError(self.name, f"bad value {value!r} for {var.type} "
                                                f"variable {n!r}") from None
            held = self._held.get(e.vr)
            if held is None:
                held = self._held[e.vr] = self._starts(e.vr, e.size, var.type)
            held[e.offset] = converted
            touched[e.vr] = (e.fn_type, held)
        for vr, (fn_type, held) in touched.items():
            ctype = self.fmi.CTYPES[fn_type]
            data = [x.encode() for x in held] if fn_type == "String" else held  # type: ignore[union-attr]
            args = ((ctypes.c_uint * 1)(vr), 1, (ctype * len(held))(*data))
            self._call(f"{self.fmi.PREFIX}Set{fn_type}",
                       *args, *((len(held),) if self.fmi.N_VALUES else ()))

    def _starts(self, vr: int, size: int, type: str) -> list[object]:
        """The start values of the (array) variable ``vr``, its type's zero where none."""
        out: list[object] = [_ZERO[type]] * size
        for n, e in self._elements.items():
            if e.vr == vr:
                start = self._vars[n].start
                if start is not None:
                    out[e.offset] = _CONVERT[type](start)
        return out

    def initialize(self) -> None:
        """Enter and exit initialisation mode."""
        self._fill_inputs()
        self.fmi.initialize()

    def _fill_inputs(self) -> None:
        """FMI 3: the unbound elements of bound input arrays carry their start or set values
        (a set call writes the whole array)."""
        for b in self._u_blocks:
            if not b.whole:
                for vr, at in b.bases.items():
                    e = next(e for e in self._elements.values() if e.vr == vr)
                    held = self._held.get(vr) or self._starts(
                        vr, e.size, self._vars[self._names[vr]].type)
                    b.view[at:at + e.size] = held

    def write_inputs(self) -> None:
        """Push ``u`` with one ``fmi2Set<Type>`` call per type."""
        for b in self._u_blocks:
            if not self._u_direct:
                b.put(self.u)
            self._call(b.set_fn, *b.args)

    def do_step(self, t: float, h: float) -> bool:
        """``fmi2DoStep(t, h)``; ``False`` on ``fmi2Discard``."""
        return self.fmi.do_step(t, h)

    def read_outputs(self) -> None:
        """Refresh ``y`` with one ``fmi2Get<Type>`` call per type."""
        for b in self._y_blocks:
            self._call(b.get_fn, *b.args)
            if not self._y_direct:
                b.take(self.y)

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


def _as_str(value: object) -> str:
    return str(value)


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


_CONVERT = {"Real": float, "Integer": _as_int, "Enumeration": _as_int,
            "Boolean": lambda v: bool(_as_bool(v)), "String": _as_str}
_ZERO: dict[str, object] = {"Real": 0.0, "Integer": 0, "Enumeration": 0, "Boolean": False,
                            "String": ""}

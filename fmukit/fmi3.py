"""The FMI 3.0 binding of the kit: :class:`Fmi3KitSlave`, a pythonfmu3 ``Fmi3Slave``.

It registers one pythonfmu3 variable per :class:`~fmukit.arrays.ArrayVariable` of the
class's table (arrays with a ``<Dimension>`` where FMI 2 has ``name[i]``), after the
independent variable ``time`` (FMI 3 value reference 0; the others follow in table order).
The FMI 3 get/set calls are translated to the table's scalar value references and served by
:class:`~fmukit.slave.SlaveLogic`, exactly as in :mod:`fmukit.fmi2`: the same value stores,
parameter lifecycle and FMU-state envelope. Types map ``Real`` → ``Float64``, ``Integer`` →
``Int32``, ``Boolean`` and ``String`` unchanged.

A concrete FMU mixes a version-free model class (``do_step``'s work in ``_step(t, h)``,
the :class:`~fmukit.slave.SlaveLogic` hooks, ``ERROR_CAUSES``) with this class and sets
``MODEL_NAME``; Initialization Mode, the FMU-state bytes, ``log_categories`` and
``default_experiment`` come from :class:`~fmukit.entry_points.KitEntryPoints`, shared with
:mod:`fmukit.fmi2`. Every FMI entry point is routed through
:meth:`Fmi3KitSlave._on_error` (the exception logged under ``logStatusError``) before
pythonfmu3 turns it into an FMI error status. pythonfmu3 0.3.4 inherits pythonfmu 0.7's
reference-count defect on exceptions (its ``handle_py_exception`` drops the instance, class
and log-queue references, the destructor drops them again): :meth:`Fmi3KitSlave._on_error`
balances them like :mod:`fmukit.fmi2` (:mod:`fmukit.pythonfmu_workarounds`).
"""

from __future__ import annotations

from typing import Any

from pythonfmu3 import (
    Boolean,
    DefaultExperiment,
    Dimension,
    Float64,
    Fmi3Causality,
    Fmi3Initial,
    Fmi3Slave,
    Fmi3Status,
    Fmi3Variability,
    Int32,
    String,
)

from fmukit.arrays import ArrayVariable, array_view
from fmukit.entry_points import KitEntryPoints
from fmukit.entry_points import log_categories as kit_log_categories
from fmukit.errors import VariableTypeError
from fmukit.pythonfmu_workarounds import balance_decref, guarded

__all__ = ["FMI3_TYPES", "Fmi3KitSlave", "log_categories"]

FMI3_TYPES: dict[str, str] = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean",
                              "String": "String"}
"""FMI 3 type of each table type."""

_CLASSES: dict[str, Any] = {"Real": Float64, "Integer": Int32, "Boolean": Boolean,
                            "String": String}
_TIME_VR = 0
_DESCRIPTIVE = ("author", "description", "version", "license", "copyright",
                "default_experiment")


def log_categories(error_causes: str) -> dict[str, str]:
    """The log categories of a kit FMU; ``error_causes`` names what ``fmi3Error`` reports."""
    return kit_log_categories(error_causes, "fmi3")


def _accessors(type: str) -> tuple[Any, Any]:
    """The guarded ``get_<fmi3 type>`` and ``set_<fmi3 type>`` entry points of one type."""

    @guarded
    def get(self: Fmi3KitSlave, vrs: list[int]) -> list[Any]:
        if type == "Real" and vrs == self._out3:
            return self.get_values(type, self._real_outputs)  # the common request
        if vrs == [_TIME_VR] and type == "Real":
            return [self._time]
        return self.get_values(type, self._scalars(type, vrs))

    @guarded
    def set_(self: Fmi3KitSlave, vrs: list[int], values: list[Any]) -> None:
        if type == "Real" and vrs == self._in3:
            self.set_values(type, self._real_inputs, values)  # the common request
            return
        scalars = self._scalars(type, vrs)
        if len(values) != len(scalars):
            raise ValueError(f"{len(values)} values for {len(scalars)} elements of the "
                             f"value references {vrs}")
        self.set_values(type, scalars, values)

    name = FMI3_TYPES[type].lower()
    get.__name__, set_.__name__ = f"get_{name}", f"set_{name}"
    return get, set_


class Fmi3KitSlave(KitEntryPoints, Fmi3Slave):
    """A pythonfmu3 FMI 3.0 Co-Simulation slave over :class:`~fmukit.slave.SlaveLogic`."""

    FMI = "fmi3"
    _EXPERIMENT_CLASS = DefaultExperiment

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        for attr in _DESCRIPTIVE:  # pythonfmu3's __init__ shadows them with None
            setattr(self, attr, getattr(type(self), attr, None))
        self._time = 0.0
        self._arrays: list[ArrayVariable | None] = [None]  # by FMI 3 value reference
        self.register_variable(Float64("time", causality=Fmi3Causality.independent,
                                       variability=Fmi3Variability.continuous,
                                       description="simulation time [s]", unit="s",
                                       getter=lambda: self._time))
        for a in array_view(self.TABLE):
            self._arrays.append(a)
            self.register_variable(self._make_variable(a))
        self._out3 = self._select3("Real", "output")
        self._in3 = self._select3("Real", "input")

    def _select3(self, type: str, causality: str) -> list[int]:
        return [vr for vr, a in enumerate(self._arrays)
                if a is not None and a.type == type and a.causality == causality]

    def _make_variable(self, a: ArrayVariable) -> Any:
        kw: dict[str, Any] = {"causality": getattr(Fmi3Causality, a.causality),
                              "description": a.description,
                              "variability": getattr(Fmi3Variability, a.variability)}
        if a.causality == "parameter":
            kw["initial"] = Fmi3Initial.exact
        if a.type == "Real":
            kw["unit"] = a.unit
        if a.size is not None:
            kw["dimensions"] = [Dimension(start=str(a.size))]
        vrs = list(a.vrs)
        if a.size is None:
            return _CLASSES[a.type](a.name, getter=lambda: self.get_values(a.type, vrs)[0],
                                    setter=lambda x: self.set_values(a.type, vrs, [x]), **kw)
        return _CLASSES[a.type](a.name, getter=lambda: self.get_values(a.type, vrs),
                                setter=lambda x: self.set_values(a.type, vrs, list(x)), **kw)

    def _scalars(self, type: str, vrs: list[int]) -> list[int]:
        """The table value references of the elements of the FMI 3 variables ``vrs``."""
        out: list[int] = []
        for vr in vrs:
            a = self._arrays[vr] if 0 <= vr < len(self._arrays) else None
            if a is None or a.type != type:
                raise VariableTypeError(vr, FMI3_TYPES[type])
            out.extend(a.vrs)
        return out

    def _on_error(self, exc: BaseException) -> None:
        """Log ``exc`` under ``logStatusError`` and balance pythonfmu3's references (the
        caller re-raises)."""
        self.log(f"{type(exc).__name__}: {exc}", Fmi3Status.error, "logStatusError")
        balance_decref(self, type(self), self.log_queue)  # dropped twice, as in pythonfmu

    # ------------------------------------------------------------------ FMI calls
    def setup_experiment(self, start_time: float) -> None:
        self._time = float(start_time)

    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        self._step(current_time, step_size)
        self._time = current_time + step_size
        return True

    get_float64, set_float64 = _accessors("Real")
    get_boolean, set_boolean = _accessors("Boolean")
    get_int32, set_int32 = _accessors("Integer")
    get_string, set_string = _accessors("String")

    # ------------------------------------------------------------------ FMU state
    @guarded
    def _get_fmu_state(self) -> dict[str, Any]:
        return {**self.state(), "time": self._time}

    @guarded
    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        self.restore(state)
        self._time = float(state.get("time", self._time))

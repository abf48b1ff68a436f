"""The FMI 2.0 binding of the kit: :class:`Fmi2KitSlave`, a pythonfmu ``Fmi2Slave``.

It registers one pythonfmu variable per row of the class's
:class:`~fmukit.variables.VariableTable` (value reference = table position), maps the FMI
get/set calls, the Initialization Mode and the FMU-state calls onto
:class:`~fmukit.slave.SlaveLogic`, and routes every exception of an FMI entry point through
:meth:`Fmi2KitSlave._on_error` (logged under ``logStatusError``, pythonfmu's references
balanced: :mod:`fmukit.pythonfmu_workarounds`). Initialization Mode, the FMU-state bytes,
``log_categories`` and ``default_experiment`` come from
:class:`~fmukit.entry_points.KitEntryPoints` (shared with :mod:`fmukit.fmi3`). A concrete
FMU sets ``TABLE``, ``MODEL_NAME``, ``ERROR_CAUSES``, the descriptive class attributes
pythonfmu reads, and implements ``_step(t, h)`` and the model hooks of
:class:`~fmukit.slave.SlaveLogic`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real, String
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status

from fmukit.entry_points import KitEntryPoints
from fmukit.entry_points import log_categories as kit_log_categories
from fmukit.pythonfmu_workarounds import balance_decref, guarded
from fmukit.variables import Variable

__all__ = ["Fmi2KitSlave", "log_categories"]

_CLASSES = {"Real": Real, "Boolean": Boolean, "Integer": Integer, "String": String}


def log_categories(error_causes: str) -> dict[str, str]:
    """The log categories of a kit FMU; ``error_causes`` names what ``fmi2Error`` reports
    (``"bad parameter, divergence"``)."""
    return kit_log_categories(error_causes, "fmi2")


def _accessors(type: str) -> tuple[Callable[..., list[Any]], Callable[..., None]]:
    """The guarded ``get_<type>`` and ``set_<type>`` FMI entry points of one FMI type."""

    @guarded
    def get(self: Fmi2KitSlave, vrs: list[int]) -> list[Any]:
        return self.get_values(type, vrs)

    @guarded
    def set_(self: Fmi2KitSlave, vrs: list[int], values: list[Any]) -> None:
        self.set_values(type, vrs, values)

    get.__name__, set_.__name__ = f"get_{type.lower()}", f"set_{type.lower()}"
    return get, set_


class Fmi2KitSlave(KitEntryPoints, Fmi2Slave):
    """A pythonfmu FMI 2.0 Co-Simulation slave over :class:`~fmukit.slave.SlaveLogic`."""

    FMI = "fmi2"
    _EXPERIMENT_CLASS = DefaultExperiment

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        for v in self.TABLE:
            self.register_variable(self._make_variable(v))

    def _make_variable(self, v: Variable) -> Real | Boolean | Integer | String:
        kw: dict[str, Any] = {"causality": getattr(Fmi2Causality, v.causality),
                              "description": v.description,
                              "variability": getattr(Fmi2Variability, v.variability)}
        if v.causality == "parameter":
            kw["initial"] = Fmi2Initial.exact
        vr, t = v.vr, v.type
        k = vr - self.TABLE.block(t).start
        store = self._values[t]
        if v.causality == "output":
            return _CLASSES[t](v.name, getter=lambda: store[k], **kw)
        setter = getattr(self, f"set_{t.lower()}")  # the guarded FMI entry point
        return _CLASSES[t](v.name, getter=lambda: store[k],
                           setter=lambda x: setter([vr], [x]), **kw)

    def _on_error(self, exc: BaseException) -> None:
        """Log ``exc`` with a category and balance pythonfmu's references (caller re-raises)."""
        self.log(f"{type(exc).__name__}: {exc}", Fmi2Status.error, "logStatusError")
        balance_decref(self, type(self), self.log_queue)  # dropped twice by pythonfmu

    # ------------------------------------------------------------------ FMI calls
    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        self._step(current_time, step_size)
        return True

    get_real, set_real = _accessors("Real")
    get_boolean, set_boolean = _accessors("Boolean")
    get_integer, set_integer = _accessors("Integer")
    get_string, set_string = _accessors("String")

    # ------------------------------------------------------------------ FMU state
    @guarded
    def _get_fmu_state(self) -> dict[str, Any]:
        return self.state()

    @guarded
    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        self.restore(state)

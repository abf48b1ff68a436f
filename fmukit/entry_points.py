"""What the FMI 2.0 and FMI 3.0 bindings share: pythonfmu and pythonfmu3 call the same
Python methods, so one class serves both (:class:`KitEntryPoints`).

It routes Initialization Mode, the step and the FMU-state bytes onto
:class:`~fmukit.slave.SlaveLogic`, every entry point through ``_on_error``
(:func:`~fmukit.pythonfmu_workarounds.guarded`), and fills in, for every concrete FMU class,
the class attributes the two libraries read, from version-free ones the FMU declares:

- ``ERROR_CAUSES`` (``"bad parameter, divergence"``) → ``log_categories`` with the version's
  status names (``fmi2Error`` / ``fmi3Error``);
- ``EXPERIMENT`` ``(start, stop, step)`` [s] → ``default_experiment`` (the library's class,
  given by the binding as ``_EXPERIMENT_CLASS``).

A binding (:mod:`fmukit.fmi2`, :mod:`fmukit.fmi3`) sets ``FMI`` (``fmi2``/``fmi3``: the
prefix of FMI names in messages) and ``_EXPERIMENT_CLASS``; a concrete FMU implements
``_step(t, h)`` and the model hooks. Imports no pythonfmu.
"""

from __future__ import annotations

from typing import Any, ClassVar

from fmukit.pythonfmu_workarounds import guarded
from fmukit.slave import SlaveLogic

__all__ = ["KitEntryPoints", "log_categories"]


def log_categories(error_causes: str, fmi: str = "fmi2") -> dict[str, str]:
    """The log categories of a kit FMU; ``error_causes`` names what ``<fmi>Error`` reports
    (``"bad parameter, divergence"``), ``fmi`` is ``fmi2`` or ``fmi3``."""
    return {
        "logStatusWarning": f"Log messages with {fmi}Warning status.",
        "logStatusDiscard": f"Log messages with {fmi}Discard status.",
        "logStatusError": f"Log messages with {fmi}Error status ({error_causes}).",
        "logStatusFatal": f"Log messages with {fmi}Fatal status.",
        "logAll": "Log all messages.",
    }


class KitEntryPoints(SlaveLogic):
    """The entry points both libraries call (see the module docstring).

    Class attributes
    ----------------
    FMI : str
        ``fmi2`` or ``fmi3`` (set by the binding).
    ERROR_CAUSES : str
        What the FMU's error status reports (set by the FMU).
    EXPERIMENT : tuple of float
        Default experiment ``(start, stop, step)`` [s].
    """

    FMI: ClassVar[str] = "fmi"
    ERROR_CAUSES: ClassVar[str] = "bad parameter"
    EXPERIMENT: ClassVar[tuple[float, float, float]] = (0.0, 5.0, 1e-3)
    _EXPERIMENT_CLASS: ClassVar[Any] = None

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        if cls._EXPERIMENT_CLASS is not None:
            start, stop, step = cls.EXPERIMENT
            cls.default_experiment = cls._EXPERIMENT_CLASS(start_time=start, stop_time=stop,
                                                           step_size=step)
            cls.log_categories = log_categories(cls.ERROR_CAUSES, cls.FMI)

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)  # the library's slave
        self.modelName = self.MODEL_NAME
        self._init_values()

    def _step(self, current_time: float, step_size: float) -> None:
        """Advance the model from ``current_time`` by ``step_size`` [s] (the FMU's work)."""
        raise NotImplementedError

    @guarded
    def enter_initialization_mode(self) -> None:
        self._enter_initialization()

    @guarded
    def exit_initialization_mode(self) -> None:
        self._exit_initialization()

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return SlaveLogic.state_to_bytes(state)

    @classmethod
    def _fmu_state_from_bytes(cls, state: bytes) -> dict[str, Any]:
        # never raises: an exception here would hit the libraries' reference bug without an
        # instance to balance it; _set_fmu_state reports the problem instead
        return cls.state_from_bytes(state)

"""FMI 2.0 Co-Simulation slave of the controller: a thin fmukit adapter over ExoController.

:class:`~controller_fmu.fmu_logic.ExoControllerLogic` does the work (parameters, the step
and its timing, the FMU state; see there), :class:`fmukit.fmi2.Fmi2KitSlave` is the
pythonfmu binding (pythonfmu 0.7 workarounds: :mod:`fmukit.pythonfmu_workarounds`). The
FMI 3.0 twin is :mod:`controller_fmu.fmu3`.
"""

from __future__ import annotations

from pythonfmu.default_experiment import DefaultExperiment

from controller_fmu.fmu_logic import DESCRIPTION, ExoControllerLogic
from fmukit.fmi2 import Fmi2KitSlave, log_categories
from fmukit.pythonfmu_workarounds import guarded

__all__ = ["MODEL_NAME", "ExoControllerSlave"]

MODEL_NAME = "ExoController"
"""FMI model name and model identifier (``ExoController.fmu``)."""


class ExoControllerSlave(ExoControllerLogic, Fmi2KitSlave):
    """The ExoController FMU (see :mod:`controller_fmu.variables` for its variables)."""

    MODEL_NAME, FMI = MODEL_NAME, "fmi2"
    description = DESCRIPTION
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = log_categories("bad parameter, bad input")

    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        self._step(current_time, step_size)
        return True

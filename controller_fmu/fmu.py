"""FMI 2.0 Co-Simulation slave of the controller: a thin fmukit adapter over ExoController.

:class:`~controller_fmu.fmu_logic.ExoControllerLogic` does the work (parameters, the step
and its timing, the FMU state; see there), :class:`fmukit.fmi2.Fmi2KitSlave` is the
pythonfmu binding (pythonfmu 0.7 workarounds: :mod:`fmukit.pythonfmu_workarounds`). The
FMI 3.0 twin is :mod:`controller_fmu.fmu3`.
"""

from __future__ import annotations

from controller_fmu.fmu_logic import ExoControllerLogic
from fmukit.fmi2 import Fmi2KitSlave

__all__ = ["MODEL_NAME", "ExoControllerSlave"]

MODEL_NAME = "ExoController"
"""FMI model name and model identifier (``ExoController.fmu``)."""


class ExoControllerSlave(ExoControllerLogic, Fmi2KitSlave):
    """The ExoController FMU (see :mod:`controller_fmu.variables` for its variables)."""

    MODEL_NAME = MODEL_NAME

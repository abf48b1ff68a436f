"""FMI 3.0 Co-Simulation slave of the controller (``ExoController3.fmu``, pythonfmu3).

The same :class:`~controller_fmu.fmu_logic.ExoControllerLogic` as the FMI 2.0 slave
(:mod:`controller_fmu.fmu`) under the kit's FMI 3 binding (:class:`fmukit.fmi3.Fmi3KitSlave`):
the variables of :data:`controller_fmu.variables.TABLE` with arrays (the inputs ``q[1]`` …
``q[10]`` become ``q`` of dimension 10, like the plant's outputs), after ``time``.
"""

from __future__ import annotations

from pythonfmu3 import DefaultExperiment

from controller_fmu.fmu_logic import DESCRIPTION, ExoControllerLogic
from fmukit.fmi3 import Fmi3KitSlave, log_categories

__all__ = ["MODEL_NAME", "ExoController3Slave"]

MODEL_NAME = "ExoController3"
"""FMI model name and model identifier (``ExoController3.fmu``)."""


class ExoController3Slave(ExoControllerLogic, Fmi3KitSlave):
    """The ExoController3 FMU (the variables of :mod:`controller_fmu.variables`, as arrays)."""

    MODEL_NAME, FMI = MODEL_NAME, "fmi3"
    description = DESCRIPTION
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = log_categories("bad parameter, bad input")

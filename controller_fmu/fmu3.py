"""FMI 3.0 Co-Simulation slave of the controller (``ExoController3.fmu``, pythonfmu3).

The same :class:`~controller_fmu.fmu_logic.ExoControllerLogic` as the FMI 2.0 slave
(:mod:`controller_fmu.fmu`) under the kit's FMI 3 binding (:class:`fmukit.fmi3.Fmi3KitSlave`):
the variables of :data:`controller_fmu.variables.TABLE` with arrays (the inputs ``q[1]`` …
``q[10]`` become ``q`` of dimension 10, like the plant's outputs), after ``time``.
"""

from __future__ import annotations

from controller_fmu.fmu_logic import ExoControllerLogic
from fmukit.fmi3 import Fmi3KitSlave

__all__ = ["MODEL_NAME", "ExoController3Slave"]

MODEL_NAME = "ExoController3"
"""FMI model name and model identifier (``ExoController3.fmu``)."""


class ExoController3Slave(ExoControllerLogic, Fmi3KitSlave):
    """The ExoController3 FMU (the variables of :mod:`controller_fmu.variables`, as arrays)."""

    MODEL_NAME = MODEL_NAME

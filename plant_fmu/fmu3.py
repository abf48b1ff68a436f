"""FMI 3.0 Co-Simulation slave of the plant (``ExoPlant3.fmu``, pythonfmu3).

The same :class:`~plant_fmu.fmu_logic.ExoPlantLogic` as the FMI 2.0 slave
(:mod:`plant_fmu.fmu`) under the kit's FMI 3 binding (:class:`fmukit.fmi3.Fmi3KitSlave`):
the variables of :data:`plant_fmu.fmu_variables.TABLE` with arrays (``q`` of dimension 10
where FMI 2 has ``q[1]`` … ``q[10]``), after the independent variable ``time``.
"""

from __future__ import annotations

from fmukit.fmi3 import Fmi3KitSlave
from plant_fmu.fmu_logic import ExoPlantLogic

__all__ = ["MODEL_NAME", "ExoPlant3Slave"]

MODEL_NAME = "ExoPlant3"
"""FMI model name and model identifier (``ExoPlant3.fmu``, ``binaries/*/ExoPlant3.so``)."""


class ExoPlant3Slave(ExoPlantLogic, Fmi3KitSlave):
    """The ExoPlant3 FMU (the variables of :mod:`plant_fmu.fmu_variables`, as arrays)."""

    MODEL_NAME = MODEL_NAME

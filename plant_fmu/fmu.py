"""FMI 2.0 Co-Simulation slave of the plant: a thin fmukit adapter over ExoPlant.

:class:`~plant_fmu.fmu_logic.ExoPlantLogic` does the work (value stores, parameters, the
step, the FMU state; see there), :class:`fmukit.fmi2.Fmi2KitSlave` is the pythonfmu binding.
The pythonfmu 0.7 workarounds are the kit's (:mod:`fmukit.pythonfmu_workarounds`;
docs/plant.md). The FMI 3.0 twin is :mod:`plant_fmu.fmu3`.
"""

from __future__ import annotations

from fmukit.fmi2 import Fmi2KitSlave
from plant_fmu.fmu_logic import ExoPlantLogic

__all__ = ["MODEL_NAME", "ExoPlantSlave"]

MODEL_NAME = "ExoPlant"
"""FMI model name and model identifier (``ExoPlant.fmu``, ``binaries/*/ExoPlant.so``)."""


class ExoPlantSlave(ExoPlantLogic, Fmi2KitSlave):
    """The ExoPlant FMU (see :mod:`plant_fmu.fmu_variables` for its variables)."""

    MODEL_NAME = MODEL_NAME

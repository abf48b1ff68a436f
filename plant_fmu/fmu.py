"""FMI 2.0 Co-Simulation slave of the plant: a thin fmukit adapter over ExoPlant.

:class:`~plant_fmu.fmu_logic.ExoPlantLogic` does the work (value stores, parameters, the
step, the FMU state; see there), :class:`fmukit.fmi2.Fmi2KitSlave` is the pythonfmu binding.
The pythonfmu 0.7 workarounds are the kit's (:mod:`fmukit.pythonfmu_workarounds`;
docs/plant.md). The FMI 3.0 twin is :mod:`plant_fmu.fmu3`.
"""

from __future__ import annotations

from pythonfmu.default_experiment import DefaultExperiment

from fmukit.fmi2 import Fmi2KitSlave, log_categories
from fmukit.pythonfmu_workarounds import guarded
from plant_fmu.fmu_logic import DESCRIPTION, ExoPlantLogic

__all__ = ["MODEL_NAME", "ExoPlantSlave"]

MODEL_NAME = "ExoPlant"
"""FMI model name and model identifier (``ExoPlant.fmu``, ``binaries/*/ExoPlant.so``)."""


class ExoPlantSlave(ExoPlantLogic, Fmi2KitSlave):
    """The ExoPlant FMU (see :mod:`plant_fmu.fmu_variables` for its variables)."""

    MODEL_NAME, FMI = MODEL_NAME, "fmi2"
    description = DESCRIPTION
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = log_categories("bad parameter, divergence")

    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        self._step(current_time, step_size)
        return True

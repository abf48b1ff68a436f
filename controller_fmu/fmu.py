"""FMI 2.0 Co-Simulation slave of the controller: a thin fmukit adapter over ExoController.

Values live in one store per FMI type indexed by value reference
(:data:`controller_fmu.variables.TABLE`; :class:`fmukit.slave.SlaveLogic`). The controller
is built from the parameters at the first output read in Initialization Mode or at
``fmi2ExitInitializationMode`` (planning the gait takes ~1-2 s); a bad parameter raises
``ConfigError`` naming it, logged under ``logStatusError`` and returned as an FMI error.
Parameters cannot change afterwards.

``fmi2DoStep(t_k, h)`` samples the inputs set at ``t_k`` (the plant outputs at ``t_k``),
computes the torques and the reference of sample ``k`` and holds them as outputs over the
step: outputs change only in ``fmi2DoStep`` (no direct feedthrough). A Gauss-Seidel master
that steps this FMU before the plant applies ``tau_k = C(y_k)`` over ``[t_k, t_{k+1}]``,
exactly like the in-process controller. ``h`` must equal the parameter ``dt``.

FMU state (get/set/serialise): the kit's envelope of the FMI values with
:meth:`~controller_fmu.core.ExoController.save_state` (stabiliser and law memory, exact;
base64) under ``"core"``. pythonfmu 0.7 workarounds: :mod:`fmukit.pythonfmu_workarounds`.
"""

from __future__ import annotations

import base64
from typing import Any

import numpy as np
from pythonfmu.default_experiment import DefaultExperiment

from controller_fmu.core import ExoController
from controller_fmu.settings import ControllerSettings
from controller_fmu.variables import TABLE
from fmukit.fmi2 import Fmi2KitSlave, log_categories
from fmukit.pythonfmu_workarounds import guarded

__all__ = ["MODEL_NAME", "ExoControllerSlave"]

MODEL_NAME = "ExoController"
"""FMI model name and model identifier (``ExoController.fmu``)."""


class ExoControllerSlave(Fmi2KitSlave):
    """The ExoController FMU (see :mod:`controller_fmu.variables` for its variables)."""

    TABLE, MODEL_NAME, MODEL_STATE_KEY = TABLE, MODEL_NAME, "core"
    description = ("Walking controller of the 10-DOF exoskeleton (paper sections 3-4): planned "
                   "ZMP gait, stabiliser and one joint law (pid, tde-ipid, tde-ipidesmc); "
                   "plant measurements in, joint torques out")
    author, version, license = "exocosim", "0.1.0", "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = log_categories("bad parameter, bad input")

    # ------------------------------------------------------------------ model hooks
    def _build_model(self, parameters: dict[str, Any]) -> ExoController:
        return ExoController(ControllerSettings.from_parameters(parameters))

    def _copy_outputs(self) -> None:
        core: ExoController = self._model
        self._real[self._real_out_slice] = np.concatenate((core.tau, core.q_ref))  # in order

    def _save_model(self) -> str:
        return base64.b64encode(self._model.save_state()).decode("ascii")

    def _load_model(self, text: str) -> None:
        self._model.load_state(base64.b64decode(text))

    # ------------------------------------------------------------------ FMI calls
    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        core: ExoController | None = self._model
        if core is None or not self._initialized:
            raise RuntimeError("fmi2DoStep before fmi2ExitInitializationMode")
        dt = core.settings.dt
        if abs(step_size - dt) > 1e-9 * dt:
            raise ValueError(f"communication step {step_size!r} s differs from the sample "
                             f"period dt = {dt!r} s")
        core.step(current_time, self._real[self._real_in_slice].copy())  # all inputs
        self._copy_outputs()
        return True

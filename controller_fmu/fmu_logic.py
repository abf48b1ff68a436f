"""The controller FMU's work, independent of the FMI version: :class:`ExoControllerLogic`.

The FMI 2.0 slave (:mod:`controller_fmu.fmu`, pythonfmu) and the FMI 3.0 slave
(:mod:`controller_fmu.fmu3`, pythonfmu3) mix this class with their kit binding. Values live
in one store per FMI type indexed by the table's value references
(:data:`controller_fmu.variables.TABLE`; :class:`fmukit.slave.SlaveLogic`). The controller
is built from the parameters at the first output read in Initialization Mode or at the exit
of Initialization Mode (planning the gait takes ~1-2 s); a bad parameter raises
``ConfigError`` naming it, logged under ``logStatusError`` and returned as an FMI error.
Parameters cannot change afterwards.

A step ``(t_k, h)`` samples the inputs set at ``t_k`` (the plant outputs at ``t_k``),
computes the torques and the reference of sample ``k`` and holds them as outputs over the
step: outputs change only in the step (no direct feedthrough). A Gauss-Seidel master that
steps this FMU before the plant applies ``tau_k = C(y_k)`` over ``[t_k, t_{k+1}]``, exactly
like the in-process controller. ``h`` must equal the parameter ``dt``.

FMU state (get/set/serialise): the kit's envelope of the FMI values with
:meth:`~controller_fmu.core.ExoController.save_state` (stabiliser and law memory, exact;
base64) under ``"core"``. Imports no pythonfmu.
"""

from __future__ import annotations

import base64
from typing import Any, ClassVar

import numpy as np

from controller_fmu.core import ExoController
from controller_fmu.settings import ControllerSettings
from controller_fmu.variables import TABLE
from fmukit.slave import SlaveLogic

__all__ = ["DESCRIPTION", "ExoControllerLogic"]

DESCRIPTION = ("Walking controller of the 10-DOF exoskeleton (paper sections 3-4): planned "
               "ZMP gait, stabiliser and one joint law (pid, tde-ipid, tde-ipidesmc); "
               "plant measurements in, joint torques out")
"""The FMU's description (both FMI versions)."""


class ExoControllerLogic(SlaveLogic):
    """Model hooks and the step of the controller FMU (see the module docstring).
    (``FMI``, the prefix of FMI names in messages, is the binding's.)"""

    TABLE, MODEL_STATE_KEY = TABLE, "core"
    FMI: ClassVar[str]
    ERROR_CAUSES: ClassVar[str] = "bad parameter, bad input"
    description: ClassVar[str] = DESCRIPTION
    author, version, license = "exocosim", "0.1.0", "MIT"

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

    # ------------------------------------------------------------------ the step
    def _step(self, current_time: float, step_size: float) -> None:
        """Sample the inputs at ``current_time`` [s] and hold the new torques."""
        core: ExoController | None = self._model
        if core is None or not self._initialized:
            raise RuntimeError(f"{self.FMI}DoStep before {self.FMI}ExitInitializationMode")
        dt = core.settings.dt
        if abs(step_size - dt) > 1e-9 * dt:
            raise ValueError(f"communication step {step_size!r} s differs from the sample "
                             f"period dt = {dt!r} s")
        core.step(current_time, self._real[self._real_in_slice].copy())  # all inputs
        self._copy_outputs()

"""FMI 2.0 Co-Simulation slave of the plant: a thin fmukit adapter over ExoPlant.

Values live in one store per FMI type indexed by value reference (table
:data:`plant_fmu.fmu_variables.TABLE`; :class:`fmukit.slave.SlaveLogic`), so a
``fmi2GetReal`` of all outputs is one numpy slice and one ``tolist``. Parameters are read
when the plant is built: at the first output read in Initialization Mode or at
``fmi2ExitInitializationMode``; a bad value raises :class:`~plant_fmu.errors.ParameterError`,
logged under ``logStatusError`` and returned as ``fmi2Error``. Parameters cannot change after
initialisation.

FMU state (get/set/serialise) is the kit's envelope of the FMI values with the full
:class:`~plant_fmu.state.PlantState` (DART positions, velocities, accelerations, held inputs,
cached outputs) under ``"plant"``. The pythonfmu 0.7 workarounds are the kit's
(:mod:`fmukit.pythonfmu_workarounds`; docs/plant.md).
"""

from __future__ import annotations

from typing import Any

from pythonfmu.default_experiment import DefaultExperiment

from fmukit.fmi2 import Fmi2KitSlave, log_categories
from fmukit.pythonfmu_workarounds import guarded
from plant_fmu.fmu_variables import TABLE, exo_params
from plant_fmu.plant import ExoPlant
from plant_fmu.state import PlantState

__all__ = ["MODEL_NAME", "ExoPlantSlave"]

MODEL_NAME = "ExoPlant"
"""FMI model name and model identifier (``ExoPlant.fmu``, ``binaries/*/ExoPlant.so``)."""

_TAU = TABLE.span("tau")
_F_EXT = TABLE.span("F_ext")


class ExoPlantSlave(Fmi2KitSlave):
    """The ExoPlant FMU (see :mod:`plant_fmu.fmu_variables` for its variables)."""

    TABLE, MODEL_NAME, MODEL_STATE_KEY = TABLE, MODEL_NAME, "plant"
    description = ("10-DOF lower-limb exoskeleton + wearer on DART (paper section 2): joint "
                   "torques in; joint, pelvis, CoM, contact, CoP/ZMP outputs")
    author, version, license = "exocosim", "0.1.0", "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=5.0, step_size=1e-3)
    log_categories = log_categories("bad parameter, divergence")

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._f_ext_held: list[float] | None = None  # F_ext the plant holds [N], if known

    # ------------------------------------------------------------------ model hooks
    def _build_model(self, parameters: dict[str, Any]) -> ExoPlant:
        r = parameters
        params = exo_params(r)
        plant = ExoPlant(params, base=r["base"], terrain=r["terrain"],
                         stair_count=r["stair_count"], stair_rise=r["stair_rise"],
                         stair_run=r["stair_run"], stair_start=r["stair_start"],
                         dart_step=r["dart_step"])
        plant.reset(position=(r["start_x"], r["start_y"]))
        self._f_ext_held = [0.0, 0.0, 0.0]  # a fresh plant holds no external force
        return plant

    def _copy_outputs(self) -> None:
        plant: ExoPlant = self._model
        self._real[self._real_out_slice] = plant.output_vector()  # all real outputs, in order
        self._values["Boolean"][:] = plant.output_flags().tolist()

    def _save_model(self) -> str:
        return self._model.save_state().to_bytes().decode("utf-8")

    def _load_model(self, text: str) -> None:
        self._model.restore_state(PlantState.from_bytes(text.encode("utf-8")))
        self._f_ext_held = None  # the restored plant holds the state's F_ext

    def _on_error(self, exc: BaseException) -> None:
        super()._on_error(exc)
        self._model = None  # a failed plant is rebuilt, never continued

    # ------------------------------------------------------------------ FMI calls
    @guarded
    def do_step(self, current_time: float, step_size: float) -> bool:
        plant: ExoPlant | None = self._model
        if plant is None or not self._initialized:
            raise RuntimeError("fmi2DoStep before fmi2ExitInitializationMode")
        if abs(current_time - plant.time) > 1e-9 * max(1.0, abs(current_time)):
            raise RuntimeError(f"fmi2DoStep at t = {current_time!r} s but the plant is at "
                               f"t = {plant.time!r} s")
        if self._inputs_dirty:
            plant.set_torques(self._real[_TAU])
            f_ext = self._real[_F_EXT].tolist()
            if f_ext != self._f_ext_held:  # the common case: F_ext unchanged, still held
                plant.set_external_force(f_ext)
                self._f_ext_held = f_ext
            self._inputs_dirty = False
        plant.advance(step_size)
        self._copy_outputs()
        return True

"""The plant FMU's work, independent of the FMI version: :class:`ExoPlantLogic`.

The FMI 2.0 slave (:mod:`plant_fmu.fmu`, pythonfmu) and the FMI 3.0 slave
(:mod:`plant_fmu.fmu3`, pythonfmu3) both mix this class with their kit binding
(:mod:`fmukit.fmi2`, :mod:`fmukit.fmi3`), so the two FMUs build the same
:class:`~plant_fmu.plant.ExoPlant` from the same parameters, copy the same outputs and save
the same state. Values live in one store per FMI type indexed by the table's value
references (:data:`plant_fmu.fmu_variables.TABLE`; :class:`fmukit.slave.SlaveLogic`), so
reading all outputs is one numpy slice and one ``tolist``. Parameters are read when the plant
is built: at the first output read in Initialization Mode or at the exit of Initialization
Mode; a bad value raises :class:`~plant_fmu.errors.ParameterError`, logged under
``logStatusError`` and returned as an FMI error. Parameters cannot change after
initialisation.

FMU state (get/set/serialise) is the kit's envelope of the FMI values with the full
:class:`~plant_fmu.state.PlantState` (DART positions, velocities, accelerations, held inputs,
cached outputs) under ``"plant"``. Imports no pythonfmu.
"""

from __future__ import annotations

from typing import Any, ClassVar

from fmukit.slave import SlaveLogic
from plant_fmu.actuators import ActuatorParams
from plant_fmu.fmu_variables import TABLE, exo_params
from plant_fmu.plant import ExoPlant
from plant_fmu.state import PlantState

__all__ = ["DESCRIPTION", "ExoPlantLogic"]

DESCRIPTION = ("10-DOF lower-limb exoskeleton + wearer on DART (paper section 2): joint "
               "torques in; joint, pelvis, CoM, contact, CoP/ZMP outputs")
"""The FMU's description (both FMI versions)."""

_TAU = TABLE.span("tau")
_F_EXT = TABLE.span("F_ext")


class ExoPlantLogic(SlaveLogic):
    """Model hooks and the step of the plant FMU (see the module docstring).
    (``FMI``, the prefix of FMI names in messages, is the binding's.)"""

    TABLE, MODEL_STATE_KEY = TABLE, "plant"
    FMI: ClassVar[str]
    ERROR_CAUSES: ClassVar[str] = "bad parameter, divergence"
    description: ClassVar[str] = DESCRIPTION
    author, version, license = "exocosim", "0.1.0", "MIT"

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
                         dart_step=r["dart_step"],
                         actuators=ActuatorParams.from_parameters(r))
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
        super()._on_error(exc)  # type: ignore[misc]  # the binding's
        self._model = None  # a failed plant is rebuilt, never continued

    # ------------------------------------------------------------------ the step
    def _step(self, current_time: float, step_size: float) -> None:
        """Push changed inputs into the plant and advance it by ``step_size`` [s]."""
        plant: ExoPlant | None = self._model
        fmi = self.FMI
        if plant is None or not self._initialized:
            raise RuntimeError(f"{fmi}DoStep before {fmi}ExitInitializationMode")
        if abs(current_time - plant.time) > 1e-9 * max(1.0, abs(current_time)):
            raise RuntimeError(f"{fmi}DoStep at t = {current_time!r} s but the plant is at "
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

"""Export a walking scenario as SSP 1.0: ExoController.fmu driving ExoPlant.fmu.

The controller FMU (:mod:`controller_fmu`) plans the gait, stabilises and runs the joint
law, so the archive holds only the two FMUs, name-to-name connections (each controller
input from the plant output of the same name, ``controller.tau[i] -> plant.tau[i]``), one
parameter set per FMU and the default experiment. Components are listed controller first:
a Gauss-Seidel master then applies ``tau_k = C(y_k)`` over ``[t_k, t_{k+1}]``, as
``exocosim run`` does with the in-process controller.

The plant's parameters are the ones ``exocosim run`` would set (the built standard system's
start values, including the initial posture from the walking reference). What SSP cannot
express is refused with a :class:`ConfigError` naming the key: a push disturbance,
measurement noise, a CSV reference, a foreign plant FMU, a fixed base or a disabled
stabiliser, ``[controller]`` overrides other than the scalar ones the FMU takes, and a
tuning file other than the plant preset's packaged one (the controller FMU's ``actuators``
parameter picks that; its ``armature[i]`` carry the preset's reflected inertia into the
laws' nominal model, as ``exocosim run`` does).
"""

from __future__ import annotations

import os
from pathlib import Path

from confcheck import ConfigError
from controller.tuning import preset_tuning
from controller_fmu.settings import OVERRIDE_PARAMETERS, ControllerSettings
from controller_fmu.variables import INPUTS
from orchestrator.cosim.open_fmu import model_identifier
from orchestrator.cosim.ssp.write import ComponentSpec, write_ssp
from orchestrator.exo.scenario.build import build_system, ensure_built, exo_fmu_path
from orchestrator.exo.scenario.config import Scenario
from orchestrator.exo.scenario.plant_section import EXO_MODEL_IDENTIFIER, EXO_MODEL_IDENTIFIERS

__all__ = ["CONTROLLER", "PLANT", "controller_fmu_path", "ensure_controller_fmu",
           "export_ssp", "ssp_connections"]

CONTROLLER = "controller"
PLANT = "plant"
"""Component names in the exported system."""


def controller_fmu_path() -> Path:
    """``<repo>/dist/ExoController.fmu``."""
    return exo_fmu_path().with_name("ExoController.fmu")


def ensure_controller_fmu() -> Path:
    """Return the controller FMU, building it with ``python -m controller_fmu.build`` if missing
    or stale (:func:`~orchestrator.exo.scenario.build.ensure_built`).

    Raises
    ------
    RuntimeError
        The build failed (its last output line is in the message).
    """
    return ensure_built(controller_fmu_path(), "controller_fmu.build")


def ssp_connections() -> list[tuple[str, str]]:
    """Every connection of the exported system (plant outputs first, then the torques)."""
    conns = [(f"{PLANT}.{name}", f"{CONTROLLER}.{name}") for name, _ in INPUTS]
    conns += [(f"{CONTROLLER}.tau[{i}]", f"{PLANT}.tau[{i}]") for i in range(1, 11)]
    return conns


def _refuse(scenario: Scenario) -> None:
    d = scenario.disturbance
    if d.push_force > 0.0:
        raise ConfigError("disturbance.push_force", "a push disturbance cannot be expressed "
                                                    "in SSP; remove it to export")
    if d.noise_q > 0.0:
        raise ConfigError("disturbance.noise_q", "measurement noise cannot be expressed in "
                                                 "SSP; remove it to export")
    if d.noise_ddq > 0.0:
        raise ConfigError("disturbance.noise_ddq", "measurement noise cannot be expressed in "
                                                   "SSP; remove it to export")
    if scenario.reference is not None:
        raise ConfigError("reference.csv", "the controller FMU plans its gait; a CSV "
                                           "reference cannot be exported")
    if scenario.plant.fmu is not None:
        import fmpy
        try:
            model = fmpy.read_model_description(str(scenario.plant.fmu)).modelName
        except Exception:  # noqa: BLE001 - fmpy raises bare Exception; reported just below
            model = None
        if model not in EXO_MODEL_IDENTIFIERS:
            raise ConfigError("plant.fmu", "only the exoskeleton plant (ExoPlant.fmu or "
                                           "ExoPlant3.fmu) can be exported with the "
                                           "controller FMU")
    if scenario.plant.base != "floating":
        raise ConfigError("plant.base", "the controller FMU walks; a fixed base cannot be "
                                        "exported")
    stab = (scenario.extras or {}).get("stabilizer")
    if stab is None or not stab.enabled:
        raise ConfigError("stabilizer.enabled", "the controller FMU always stabilises; a "
                                                "walk without the stabiliser cannot be "
                                                "exported")
    tuning = scenario.controller.tuning
    packaged = preset_tuning(scenario.plant.actuators)
    if tuning is not None and (packaged is None
                               or Path(tuning).resolve() != Path(packaged).resolve()):
        raise ConfigError("controller.tuning", "the controller FMU carries only the packaged "
                                               "gains of each actuator preset; a tuning file "
                                               "cannot be exported")
    for key, value in scenario.controller.overrides.items():
        if key == "type":
            continue
        if key not in OVERRIDE_PARAMETERS or isinstance(value, (list, tuple)):
            raise ConfigError(f"controller.{key}", "the controller FMU takes only the scalar "
                                                   f"overrides {', '.join(OVERRIDE_PARAMETERS)}"
                                                   "; this one cannot be exported")


def settings_of(scenario: Scenario) -> ControllerSettings:
    """The controller FMU's settings for ``scenario`` (after :func:`_refuse`)."""
    from orchestrator.exo.scenario.build import _nominal_params
    overrides = {k: float(v) for k, v in scenario.controller.overrides.items() if k != "type"}
    return ControllerSettings(controller_type=scenario.controller.type,
                              dt=float(scenario.master.step),
                              params=_nominal_params(scenario), gait=scenario.gait,
                              stabilizer=scenario.extras["stabilizer"], overrides=overrides,
                              actuators=scenario.plant.actuators)


def export_ssp(scenario: Scenario, out: str | os.PathLike[str], *,
               controller_fmu: str | os.PathLike[str] | None = None) -> Path:
    """Write ``scenario`` as an SSP archive ``out`` and return its path.

    ``controller_fmu`` defaults to ``dist/ExoController.fmu`` (built if missing), or to
    ``dist/ExoController3.fmu`` when the plant is the FMI 3.0 ``ExoPlant3.fmu``; the plant
    is the scenario's (``[plant] fmu``, default ``dist/ExoPlant.fmu``).

    Raises
    ------
    ConfigError
        The scenario holds something SSP cannot express (see the module docstring).
    RuntimeError, OSError
        A missing FMU could not be built, or ``out`` cannot be written.
    """
    _refuse(scenario)
    settings = settings_of(scenario)
    built = build_system(scenario)
    try:
        plant_values = dict(built.system.start_values.get("plant", {}))
        cfg = built.config
        plant_path = built.plant_path
    finally:
        built.system.free()
    if controller_fmu is not None:
        controller = Path(controller_fmu)
    elif model_identifier(plant_path) == f"{EXO_MODEL_IDENTIFIER}3":
        controller = ensure_built(controller_fmu_path().with_name("ExoController3.fmu"),
                                  "controller_fmu.build3")
    else:
        controller = ensure_controller_fmu()
    components = [ComponentSpec(CONTROLLER, controller, settings.to_parameters()),
                  ComponentSpec(PLANT, plant_path, plant_values)]
    return write_ssp(out, "ExoWalk", components, ssp_connections(),
                     start_time=cfg.start_time, stop_time=cfg.stop_time, step=cfg.step)

"""Assemble a scenario's components and connections (before any extension edits them).

Standard system, in stepping order::

    reference ──q_ref,dq_ref,ddq_ref──▶ controller ──u──▶ plant (FMU)
    plant ──q,dq,ddq──▶ [sensor: + noise] ──▶ controller          push ──F──▶ plant.F_ext

Component names: ``reference``, ``sensor`` (only with noise), ``controller``, ``push`` (only
with a push force), ``plant``. The plant's ``fallen`` output, if it has one, is a stop signal.
"""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

import plant_fmu
from confcheck import ConfigError
from controller.factory import make_controller
from fmukit.build import is_stale
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.isolated import ChildLimits
from orchestrator.cosim.master import MasterConfig
from orchestrator.cosim.open_fmu import open_fmu
from orchestrator.exo.scenario.blocks import (
    ControllerBlock,
    NoisySensor,
    PushDisturbance,
    ReferenceSource,
)
from orchestrator.exo.scenario.config import Scenario
from orchestrator.exo.scenario.extensions import BuildContext, extensions
from orchestrator.exo.scenario.memo import plan_gait
from orchestrator.exo.scenario.plant_section import EXO_MODEL_IDENTIFIER, EXO_MODEL_IDENTIFIERS
from orchestrator.exo.scenario.reference import Reference, grid, on_grid, reference_from_csv
from orchestrator.exo.scenario.system import SystemBuilder
from plant_fmu.actuators import preset_parameters
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = ["EXO_MODEL_IDENTIFIER", "EXO_MODEL_IDENTIFIERS", "EXO_PARAM_KEYS", "ISOLATION_KEYS",
           "Built", "build_system", "ensure_built", "ensure_exo_fmu", "exo_fmu_path", "open_plant"]


EXO_PARAM_KEYS = ("body_mass", "body_height", "payload_mass", "friction", "foot_width")
"""``[plant] parameters`` that also shape the nominal model (planner, controller α)."""
ISOLATION_KEYS = MappingProxyType({"memory_mb": "plant.memory_limit_mb",
                                   "cpu_s": "plant.cpu_limit_s",
                                   "step_timeout": "master.step_timeout"})
"""The scenario keys of an isolated plant's limits (:class:`ChildLimits` ``keys``)."""
_STAIR_KEYS = ("stair_count", "stair_rise", "stair_run", "stair_start")


@dataclass(kw_only=True)
class Built:
    """A ready system: builder, grid, nominal model, plan and reference on the grid."""

    system: SystemBuilder
    config: MasterConfig
    params: Any  # ExoParams or None
    plan: Any  # GaitPlan or None
    reference: Reference
    plant_path: Path


def exo_fmu_path() -> Path:
    """``<repo>/dist/ExoPlant.fmu``."""
    return Path(plant_fmu.__file__).resolve().parents[1] / "dist" / "ExoPlant.fmu"


def ensure_exo_fmu() -> Path:
    """Return the exoskeleton FMU, building it with ``python -m plant_fmu.build`` if missing or
    stale (:func:`ensure_built`).

    Raises
    ------
    RuntimeError
        The build failed (its last output line is in the message).
    """
    return ensure_built(exo_fmu_path(), "plant_fmu.build")


def ensure_built(path: Path, module: str) -> Path:
    """Return the FMU ``path`` (``<repo>/dist/…``), building it first with
    ``python -m <module> --dest <repo>/dist`` if it is missing or stale: its source stamp
    differs from the hash of the sources ``<module>.SPEC`` packs (:func:`fmukit.build.is_stale`;
    content decides, not modification times).

    Raises
    ------
    RuntimeError
        The build failed (its last output line is in the message).
    """
    spec = importlib.import_module(module).SPEC
    if path.is_file() and not is_stale(path, spec.files()):
        return path
    proc = subprocess.run([sys.executable, "-m", module, "--dest", str(path.parent)],
                          cwd=path.parents[1],
                          capture_output=True, text=True, env=dict(os.environ), check=False)
    if proc.returncode != 0 or not path.is_file():
        last = (proc.stderr or proc.stdout or "").strip().splitlines()
        raise RuntimeError(f"building {path} failed: {last[-1] if last else proc.returncode}")
    return path


def _nominal_params(scenario: Scenario) -> Any:
    """The nominal model of the planner and the laws: the wearer's keys of ``[plant]
    parameters`` (:data:`EXO_PARAM_KEYS`) and the actuators' reflected inertia
    ``armature[i]`` of the preset and the parameters (a datasheet figure a designer has;
    it sizes the TDE laws' Mbar by the common procedure)."""
    given: dict[str, Any] = {k: v for k, v in scenario.plant.parameters.items()
                             if k in EXO_PARAM_KEYS}
    values = {**preset_parameters(scenario.plant.actuators), **scenario.plant.parameters}
    names = [f"armature[{i}]" for i in range(1, N_JOINTS + 1)]
    if scenario.is_exoskeleton and any(n in values for n in names):
        default = ExoParams().armature
        given["armature"] = tuple(values.get(n, default[i]) for i, n in enumerate(names))
    try:
        return ExoParams(**given)
    except (TypeError, ValueError) as exc:
        raise ConfigError("plant.parameters", str(exc)) from None


def build_system(scenario: Scenario) -> Built:
    """Build the standard system of ``scenario`` and apply the extensions' ``build`` hooks.

    Raises
    ------
    ConfigError, OSError, PlanningError
        Bad configuration, missing files, or a gait that cannot be planned.
    FMUArchiveError, ComponentError, ConnectionCheckError
        A plant that is not a usable FMU, or lacks the named variables.
    """
    pl = scenario.plant
    n = pl.n_joints
    exo = scenario.is_exoskeleton
    params = _nominal_params(scenario) if exo else None
    plan = None
    if scenario.reference is not None:
        ref = reference_from_csv(scenario.reference.csv, n)
    else:
        if n != N_JOINTS:
            raise ConfigError("plant.n_joints", "the gait planner plans 10 joints; give a "
                                                "[reference] csv for other plants")
        plan = plan_gait(scenario.gait, params)
        ref = (plan.t, plan.q, plan.dq, plan.ddq)
    h = scenario.master.step
    t0 = float(ref[0][0])
    stop = scenario.master.stop_time if scenario.master.stop_time is not None else float(
        ref[0][-1])
    config = MasterConfig(step=h, stop_time=stop, start_time=t0,
                          algorithm=scenario.master.algorithm,
                          record_every=scenario.output.record_every,
                          event_detection=scenario.master.event_detection,
                          keys={"record_every": "output.record_every"})
    t_grid = grid(t0, h, config.n_steps)
    if scenario.reference is not None:
        ref_grid = reference_from_csv(scenario.reference.csv, n, t_grid)
    else:
        ref_grid = on_grid(ref, t_grid)
    path = pl.fmu if pl.fmu is not None else ensure_exo_fmu()
    system = SystemBuilder()
    try:
        plant = open_plant(scenario, path)
        law = make_controller(scenario.controller.type, dt=h, n_joints=n,
                              model=pl.model, overrides=scenario.controller.overrides,
                              params=params, tuning=scenario.controller.tuning)
        if exo:
            _warn_preset_mismatch(scenario)
        system.add(ReferenceSource("reference", t0=t0, h=h, q=ref_grid[1], dq=ref_grid[2],
                                   ddq=ref_grid[3]))
        _wire_measurements(system, scenario, n)
        system.add(ControllerBlock("controller", law))
        for i in range(1, n + 1):
            system.connect(f"reference.q_ref[{i}]", f"controller.y_ref[{i}]")
            system.connect(f"reference.dq_ref[{i}]", f"controller.dy_ref[{i}]")
            system.connect(f"reference.ddq_ref[{i}]", f"controller.ddy_ref[{i}]")
            system.connect(f"controller.u[{i}]", f"plant.{pl.name('torque', i)}")
        d = scenario.disturbance
        if d.push_force > 0.0:
            system.add(PushDisturbance("push", force=d.push_force, direction=d.push_direction,
                                       t_push=d.push_time, duration=d.push_duration))
            for j in (1, 2, 3):
                system.connect(f"push.F[{j}]", f"plant.F_ext[{j}]")
        system.add(plant)
        system.start_values["plant"] = _plant_start(scenario, plant, ref_grid, exo)
        if "fallen" in plant.variables and plant.variables["fallen"].causality == "output":
            system.stop_signals["plant.fallen"] = "fallen"
        system.record = (list(scenario.output.record) + _metric_columns(scenario, plant)
                         if scenario.output.record else None)
        ctx = BuildContext(scenario=scenario, system=system, plan=plan, params=params,
                           reference=ref_grid)
        for ext in extensions().values():
            if ext.build is not None:
                ext.build(ctx)
        _perturb_q0(scenario, plant, system.start_values["plant"])
    except BaseException:
        system.free()
        raise
    return Built(system=system, config=config, params=params, plan=plan,
                 reference=ref_grid, plant_path=Path(path))


def _warn_preset_mismatch(scenario: Scenario) -> None:
    """One line on stderr when the law's tuned gains were tuned on another actuator preset
    than this run's plant (:func:`controller.law_tables.tuned_on`)."""
    from controller.law_tables import LAW_KEYS, tuned_on
    from controller.tuning import load_tuning

    kind, tuning = scenario.controller.type, scenario.controller.tuning
    section = load_tuning(tuning)[scenario.plant.model]
    on = tuned_on(section, kind)
    table = section.get(kind)
    used = isinstance(table, dict) and any(  # a gain the scenario does not override
        k in LAW_KEYS and k not in scenario.controller.overrides for k in table)
    if used and on != scenario.plant.actuators:
        sys.stderr.write(f"exocosim: warning: the {kind} gains of "
                         f"{tuning or 'the packaged tuning'} were tuned on the {on!r} plant; "
                         f"this run's plant is {scenario.plant.actuators!r} "
                         "([plant] actuators)\n")


def open_plant(scenario: Scenario, path: str | Path) -> Any:
    """The plant component: in process or isolated as ``[plant] isolate`` says (see
    :func:`orchestrator.cosim.open_fmu.open_fmu`), with the scenario's limits."""
    pl = scenario.plant
    return open_fmu("plant", path, isolate=pl.isolate, trusted=EXO_MODEL_IDENTIFIERS,
                    limits=ChildLimits(memory_mb=pl.memory_limit_mb, cpu_s=pl.cpu_limit_s,
                                       keys=ISOLATION_KEYS),
                    step_timeout=scenario.master.step_timeout)


def _metric_columns(scenario: Scenario, plant: FMUComponent) -> list[str]:
    """Columns the summary needs, added to an explicit ``[output] record`` selection."""
    n, pl = scenario.plant.n_joints, scenario.plant
    cols = [f"reference.q_ref[{i}]" for i in range(1, n + 1)]
    cols += [f"controller.u[{i}]" for i in range(1, n + 1)]
    names = [pl.name("position", i) for i in range(1, n + 1)]
    names += ["zmp[1]", "zmp[2]", "contact_right", "contact_left", "foot_rpy_right[3]",
              "foot_rpy_left[3]"] + [f"ankle_{s}[{j}]" for s in ("right", "left")
                                     for j in (1, 2, 3)]
    has = plant.variables
    cols += [f"plant.{v}" for v in names if v in has and has[v].causality == "output"]
    return cols


def _wire_measurements(system: SystemBuilder, scenario: Scenario, n: int) -> None:
    """plant → controller measurement connections, through a noisy sensor if asked."""
    pl, d = scenario.plant, scenario.disturbance
    kinds = (("position", "y", d.noise_q), ("velocity", "dy", 0.0),
             ("acceleration", "ddy", d.noise_ddq))
    noisy = d.noise_q > 0.0 or d.noise_ddq > 0.0
    if noisy:
        names, sigma = [], []
        for kind, _, s in kinds:
            for i in range(1, n + 1):
                names.append(pl.name(kind, i))
                sigma.append(s)
        system.add(NoisySensor("sensor", names=names, sigma=sigma, seed=d.seed))
    for kind, port, _ in kinds:
        for i in range(1, n + 1):
            var = pl.name(kind, i)
            if noisy:
                system.connect(f"plant.{var}", f"sensor.{var}")
                system.connect(f"sensor.m_{var}", f"controller.{port}[{i}]")
            else:
                system.connect(f"plant.{var}", f"controller.{port}[{i}]")


def _plant_start(scenario: Scenario, plant: FMUComponent, ref: Reference,
                 exo: bool) -> dict[str, object]:
    """Plant parameters: (exoskeleton) base, terrain, stairs, q0 = q_ref(t0) and the actuator
    preset's values, then the file's."""
    given = dict(scenario.plant.parameters)
    values: dict[str, object] = {}
    has = plant.variables
    if exo:
        values["base"] = scenario.plant.base
        values["terrain"] = scenario.plant.terrain
        if scenario.gait is not None:
            for k in _STAIR_KEYS:
                if k in has:
                    values[k] = getattr(scenario.gait, k)
        q_start = np.asarray(ref[1][0])
        for i, v in enumerate(q_start, start=1):
            if f"q0[{i}]" in has:
                values[f"q0[{i}]"] = float(v)
        values.update(preset_parameters(scenario.plant.actuators))
        values = {k: v for k, v in values.items() if k in has}
    values.update(given)
    return values


def _perturb_q0(scenario: Scenario, plant: FMUComponent, values: dict[str, object]) -> None:
    """Add ``plant.q0_perturbation`` [rad] to every ``q0[i]`` of the plant's start values
    (after the extensions have set them)."""
    dq0 = scenario.plant.q0_perturbation
    if dq0 == 0.0:
        return
    has = plant.variables
    names = [k for k in (f"q0[{i}]" for i in range(1, scenario.plant.n_joints + 1)) if k in has]
    if not names:
        raise ConfigError("plant.q0_perturbation",
                          "the plant FMU has no parameters q0[1]... to perturb")
    for k in names:
        values[k] = float(values.get(k, has[k].start or 0.0)) + dq0  # type: ignore[arg-type]

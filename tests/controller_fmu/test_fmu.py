"""ExoController.fmu: a clean FMU whose outputs and state equal the plain class's."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from controller_fmu.core import N_INPUTS, ExoController
from controller_fmu.settings import ControllerSettings
from controller_fmu.variables import INPUTS

H = 1e-3


def _inputs(k: int, q0: np.ndarray) -> np.ndarray:
    """A deterministic, slowly varying measurement vector for sample k."""
    x = np.zeros(N_INPUTS)
    x[:10] = q0 + 0.01 * np.sin(0.01 * k + np.arange(10))
    x[10:20] = 0.1 * np.cos(0.01 * k + np.arange(10))
    x[20:30] = 0.5 * np.sin(0.02 * k)
    x[33], x[34] = 450.0 + 10 * np.sin(0.01 * k), 400.0
    x[35:37] = (0.03, -0.1)
    x[37:39] = (0.02, 0.1)
    return x


class _Fmu:
    def __init__(self, path: Path, start: dict[str, object] | None = None) -> None:
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName="ctrl")
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        for name, v in (start or {}).items():
            if isinstance(v, str):
                self.fmu.setString([self.vr[name]], [v])
            else:
                self.fmu.setReal([self.vr[name]], [float(v)])
        self.fmu.exitInitializationMode()
        self.inp = [self.vr[n] for n, _ in INPUTS]
        self.out = [self.vr[f"tau[{i}]"] for i in range(1, 11)] + [
            self.vr[f"q_ref[{i}]"] for i in range(1, 11)]

    def step(self, k: int, x: np.ndarray) -> list[float]:
        self.fmu.setReal(self.inp, x.tolist())
        self.fmu.doStep(currentCommunicationPoint=k * H, communicationStepSize=H)
        return self.fmu.getReal(self.out)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.fixture(scope="module")
def core() -> ExoController:
    return ExoController(ControllerSettings())


def test_validates_clean_with_units(controller_fmu_path: Path) -> None:
    """fmpy validation reports nothing; every Real has a unit; outputs have no feedthrough."""
    assert validate_fmu(str(controller_fmu_path)) == []
    md = read_model_description(str(controller_fmu_path))
    reals = [v for v in md.modelVariables if v.type == "Real"]
    assert all(v.unit for v in reals)
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert len(md.outputs) == 20 and all(u.dependencies == [] for u in md.outputs)


def test_inputs_are_plant_outputs(controller_fmu_path: Path, plant_fmu_path: Path) -> None:
    """Every input is a plant output of the same name and unit; tau[i] are plant inputs."""
    plant = {v.name: v for v in read_model_description(str(plant_fmu_path)).modelVariables}
    md = read_model_description(str(controller_fmu_path))
    for v in md.modelVariables:
        if v.causality == "input":
            assert plant[v.name].causality == "output" and plant[v.name].unit == v.unit
        if v.name.startswith("tau["):
            assert plant[v.name].causality == "input" and plant[v.name].unit == v.unit


def test_fmu_equals_plain_class(controller_fmu_path: Path, core: ExoController) -> None:
    """50 samples through fmpy give bit-identically the plain class's torques and q_ref."""
    core.reset()
    q0 = core.reference.q[0]
    f = _Fmu(controller_fmu_path)
    try:
        for k in range(50):
            x = _inputs(k, q0)
            got = f.step(k, x)
            tau = core.step(k * H, x)
            assert got == tau.tolist() + core.q_ref.tolist()
    finally:
        f.close()


def test_state_get_set_serialize_bit_identical(controller_fmu_path: Path,
                                               core: ExoController) -> None:
    """Restoring a got or a (de)serialised state continues bit-identically."""
    q0 = core.reference.q[0]
    f = _Fmu(controller_fmu_path, {"controller_type": "tde-ipid"})
    g = _Fmu(controller_fmu_path, {"controller_type": "tde-ipid"})
    try:
        for k in range(30):
            f.step(k, _inputs(k, q0))
        state = f.fmu.getFMUstate()
        data = f.fmu.serializeFMUstate(state)
        first = [f.step(k, _inputs(k, q0)) for k in range(30, 60)]
        f.fmu.setFMUstate(state)
        again = [f.step(k, _inputs(k, q0)) for k in range(30, 60)]
        g.fmu.setFMUstate(g.fmu.deSerializeFMUstate(data))
        other = [g.step(k, _inputs(k, q0)) for k in range(30, 60)]
        assert first == again == other
        f.fmu.freeFMUstate(state)
    finally:
        f.close()
        g.close()


def test_settings_round_trip() -> None:
    """to_parameters and from_parameters are inverse (stairs gait, PID, overrides, the
    harmonic-drive preset with one joint's armature changed)."""
    from controller.gait.config import GaitConfig
    from plant_fmu.params import ExoParams
    s = ControllerSettings(controller_type="pid", gait=GaitConfig(steps=4, T_o=0.5),
                           overrides={"bandwidth": 15.0})
    assert ControllerSettings.from_parameters(s.to_parameters()) == s
    hd = ControllerSettings(actuators="harmonic-drive",
                            params=ExoParams(armature=(1.0, 0.5) + (1.0,) * 8))
    assert ControllerSettings.from_parameters(hd.to_parameters()) == hd


def test_harmonic_drive_parameters_give_that_presets_law(controller_fmu_path: Path) -> None:
    """actuators = "harmonic-drive" and armature[i] = 1 kg.m2 through fmpy: the torques of
    the plain class built from those settings, bit for bit, whose law has the packaged
    harmonic-drive gains (controller/tuning_harmonic-drive.toml) on the nominal model with
    that armature; they differ from the default (ideal) FMU's."""
    from controller.factory import make_config
    from controller.tuning import preset_tuning
    from plant_fmu.params import ExoParams
    params = ExoParams(armature=(1.0,) * 10)
    hd = ExoController(ControllerSettings(actuators="harmonic-drive", params=params))
    assert hd.law.config == make_config("tde-ipidesmc", dt=H, params=params,
                                        tuning=preset_tuning("harmonic-drive"))
    assert hd.law.config != ExoController(ControllerSettings()).law.config
    start = {"actuators": "harmonic-drive", **{f"armature[{i}]": 1.0 for i in range(1, 11)}}
    q0 = hd.reference.q[0]
    f, ideal = _Fmu(controller_fmu_path, start), _Fmu(controller_fmu_path)
    try:
        for k in range(50):
            x = _inputs(k, q0)
            got, other = f.step(k, x), ideal.step(k, x)
            assert got == hd.step(k * H, x).tolist() + hd.q_ref.tolist()
        assert got[:10] != other[:10]
    finally:
        f.close()
        ideal.close()


def test_unknown_actuator_preset_is_a_config_error() -> None:
    """An unknown preset names the parameter and the known presets."""
    from confcheck import ConfigError
    with pytest.raises(ConfigError, match=r"actuators.*harmonic-drive"):
        ControllerSettings(actuators="direct-drive")


def test_bad_parameter_is_an_fmi_error(controller_fmu_path: Path) -> None:
    """An unknown controller_type fails fmi2ExitInitializationMode, naming the parameter."""
    with pytest.raises(Exception, match="fmi2ExitInitializationMode"):
        _Fmu(controller_fmu_path, {"controller_type": "lqr"})


_EXIT_SCRIPT = """
import sys
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
path, mode = sys.argv[1], sys.argv[2]
md = read_model_description(path)
vr = {v.name: v.valueReference for v in md.modelVariables}
for i in range(3):
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                    modelIdentifier="ExoController", instanceName=f"c{i}")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    if mode == "bad":
        fmu.setString([vr["controller_type"]], ["lqr"])
        try:
            fmu.exitInitializationMode()
        except FMICallException as exc:
            print(f"c{i}: {exc.function} status {exc.status}", flush=True)
        else:
            print(f"c{i}: no error", flush=True)
    else:  # any failure here raises: a traceback and exit status 1
        fmu.exitInitializationMode()
        for k in range(5):
            fmu.doStep(k * 1e-3, 1e-3)
        s = fmu.getFMUState()
        fmu.setFMUState(s)
        fmu.freeFMUState(s)
        fmu.terminate()
        print(f"c{i}: ok", flush=True)
    fmu.freeInstance()
import controller_fmu
print(controller_fmu.__file__, flush=True)
"""


PYTHONFMU_EXIT_ABORT = "corrupted double-linked list"
"""glibc's message when pythonfmu 0.7's binary reads its static PyState after the exit
handlers freed it (valgrind: invalid read inside a freed 128-byte block; the same in
ExoPlant.fmu). Depending on the heap it aborts the exiting process (6 of ~40 processes in one
hour under load, 0 of 50 otherwise); it cannot be fixed without rebuilding pythonfmu."""


@pytest.mark.parametrize("mode", ["ok", "bad"])
def test_processes_using_the_fmu_exit_cleanly(controller_fmu_path, tmp_path, mode):
    """Three fmpy processes (3 instances each) run the FMU's bundled controller_fmu copy (the
    pythonfmu 0.7 reference workarounds) to the end — every instance steps, saves and
    restores its state and terminates ("ok"), or every bad controller_type fails
    fmi2ExitInitializationMode with fmi2Fatal ("bad") — and exit 0, or abort only with
    pythonfmu 0.7's known exit defect, nothing else."""
    import subprocess
    import sys
    # pythonfmu 0.7's binary reports any exception raised in a callback as fmi2Fatal (4)
    expected = [f"c{i}: ok" if mode == "ok" else f"c{i}: fmi2ExitInitializationMode status 4"
                for i in range(3)]
    for _ in range(3):
        r = subprocess.run([sys.executable, "-c", _EXIT_SCRIPT, str(controller_fmu_path),
                            mode], capture_output=True, text=True, cwd=tmp_path, check=False)
        # exit status 0, or only pythonfmu 0.7's known abort after everything ran
        assert r.returncode == 0 or PYTHONFMU_EXIT_ABORT in r.stderr, r.stderr[-2000:]
        lines = r.stdout.strip().splitlines()
        assert lines[:-1] == expected, r.stdout[-2000:]
        assert "resources" in lines[-1]

"""The built ExoPlant.fmu: model description, FMI behaviour through fmpy and libcosim,
FMU state, error reporting and clean process exit."""

import json
import re
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

import numpy as np
import pytest

from orchestrator.cosim.errors import FMIStatusError
from orchestrator.cosim.fmu_component import FMUComponent
from plant_fmu.fmu_variables import VARIABLES
from plant_fmu.outputs import N_REAL_OUTPUTS
from plant_fmu.params import ExoParams
from plant_fmu.plant import ExoPlant
from plant_fmu.state import PlantState

from .helpers import KD, KP

Q0 = np.array(ExoParams().q0)
INPUTS = [f"tau[{j}]" for j in range(1, 11)] + [f"F_ext[{i}]" for i in range(1, 4)]
OUTPUTS = [v.name for v in VARIABLES[:N_REAL_OUTPUTS]] + ["contact_right", "contact_left", "fallen"]


def _pd(y: np.ndarray) -> np.ndarray:
    return KP * (Q0 - y[0:10]) - KD * y[10:20]


@contextmanager
def _plant(path, parameters: Mapping[str, object] | None = None,
           name: str = "plant") -> Iterator[FMUComponent]:
    """The plant FMU through the engine's FMI client: ``u`` = tau[1..10], F_ext[1..3];
    ``y`` = the real outputs, then the 3 flags; initialised with ``parameters``."""
    with FMUComponent(name, path) as c:
        c.bind(INPUTS, OUTPUTS)
        c.setup(0.0, None)
        c.set_start(parameters or {})
        c.initialize()
        c.read_outputs()
        yield c


def _run_fmpy(c: FMUComponent, n: int, t0: float = 0.0) -> tuple[np.ndarray, float]:
    """``n`` closed-loop PD steps of 1 ms from ``t0`` [s]: the outputs, the time reached."""
    out = np.empty((n, N_REAL_OUTPUTS))
    c.read_outputs()
    t = t0
    for k in range(n):
        c.u[:10] = _pd(c.y)
        c.write_inputs()
        c.do_step(t0 + k * 1e-3, 1e-3)
        t = t0 + k * 1e-3 + 1e-3
        c.read_outputs()
        out[k] = c.y[:N_REAL_OUTPUTS]
    return out, t


def _state_time(data: bytes) -> float:
    """Simulation time [s] recorded in serialised ExoPlant FMU state bytes."""
    return PlantState.from_bytes(json.loads(data)["plant"].encode("utf-8")).time


def test_fmpy_validation_is_clean(plant_fmu_path):
    """fmpy.validation.validate_fmu reports no problem."""
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(plant_fmu_path)) == []


def test_model_description_contract(plant_fmu_path):
    """Every Real has a unit, every variable a description; outputs have empty dependencies;
    capability flags are honest; the FMU carries plant_fmu and a requirements file."""
    with zipfile.ZipFile(plant_fmu_path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
        names = set(z.namelist())
    assert "resources/plant_fmu/plant.py" in names
    assert "resources/requirements.txt" in names
    cs = root.find("CoSimulation").attrib
    assert cs["canGetAndSetFMUstate"] == "true" and cs["canSerializeFMUstate"] == "true"
    assert cs["canHandleVariableCommunicationStepSize"] == "true"
    assert cs.get("providesDirectionalDerivative", "false") == "false"
    assert cs.get("canInterpolateInputs", "false") == "false"
    svs = root.find("ModelVariables").findall("ScalarVariable")
    assert [s.get("name") for s in svs] == [v.name for v in VARIABLES]
    units = {u.get("name") for u in root.find("UnitDefinitions")}
    for s in svs:
        assert s.get("description")
        real = s.find("Real")
        if real is not None:
            assert real.get("unit") in units, s.get("name")
    outputs = root.find("ModelStructure/Outputs").findall("Unknown")
    assert len(outputs) == 122  # 119 reals (62 measured or exact, 57 exact twins) + 3 flags
    assert all(u.get("dependencies") == "" for u in outputs)
    assert len(root.find("ModelStructure/InitialUnknowns")) == 122
    assert root.find("DefaultExperiment").get("stepSize") == "0.001"
    assert root.find("LogCategories") is not None
    for name in ("tau[10]", "F_ext[3]", "q[10]", "ddq[1]", "zmp[2]", "foot_rpy_left[3]",
                 "fallen", "body_mass", "base", "terrain", "stair_count", "dart_step",
                 "armature[10]", "q0[10]", "q_true[10]", "tau_applied[10]",
                 "joint_damping[10]", "coulomb_friction[1]", "torque_time_constant",
                 "actuation_delay", "no_load_speed[10]", "encoder_bits[10]", "imu_noise",
                 "imu_rate_noise", "force_sensor_noise", "noise_seed"):
        assert any(s.get("name") == name for s in svs), name


def test_fmu_matches_the_plain_class(plant_fmu_path):
    """200 closed-loop PD steps through fmpy give bit-identical outputs to ExoPlant."""
    plant = ExoPlant()
    ref = np.empty((200, N_REAL_OUTPUTS))
    for k in range(200):
        plant.set_torques(_pd(plant.output_vector()))
        plant.advance(1e-3)
        ref[k] = plant.output_vector()
    with _plant(plant_fmu_path) as client:
        got, _ = _run_fmpy(client, 200)
    np.testing.assert_array_equal(got, ref)


def test_fmpy_and_libcosim_agree(plant_fmu_path):
    """The same closed-loop PD run under libcosim and under fmpy gives identical outputs."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    n = 150
    with _plant(plant_fmu_path) as client:
        y0 = client.y[:N_REAL_OUTPUTS].copy()
        ref, _ = _run_fmpy(client, n)
    execution = CosimExecution.from_step_size(step_size=1_000_000)  # [ns]
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=str(plant_fmu_path),
                                                      instance_name="plant"))
    vr = {v.name: i for i, v in enumerate(VARIABLES)}
    vr_out = list(range(N_REAL_OUTPUTS))
    vr_in = [vr[f"tau[{j}]"] for j in range(1, 11)]
    manipulator = CosimManipulator.create_override()
    observer = CosimObserver.create_last_value()
    execution.add_manipulator(manipulator=manipulator)
    execution.add_observer(observer=observer)
    got = np.empty((n, N_REAL_OUTPUTS))
    y = y0
    for k in range(n):
        manipulator.slave_real_values(slave, vr_in, _pd(y).tolist())
        assert execution.step()
        y = np.array(observer.last_real_values(slave, vr_out))
        got[k] = y
    manipulator.reset_variables(slave, CosimVariableType.REAL, vr_in)
    del execution
    np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize("fmu", ["plant_fmu_path", "plant3_fmu_path"])
def test_get_set_state_is_bit_identical(request, fmu):
    """GetFMUstate → 100 steps → SetFMUstate → the same 100 steps: identical (ExoPlant.fmu
    through fmi2…FMUstate, ExoPlant3.fmu through fmi3…FMUState)."""
    with _plant(request.getfixturevalue(fmu)) as client:
        _, t = _run_fmpy(client, 50)
        state = client.fmi.get_fmu_state()
        first, _ = _run_fmpy(client, 100, t0=t)
        client.fmi.set_fmu_state(state)
        second, _ = _run_fmpy(client, 100, t0=t)
        client.fmi.free_fmu_state(state)
    np.testing.assert_array_equal(first, second)


@pytest.mark.parametrize("fmu", ["plant_fmu_path", "plant3_fmu_path"])
def test_serialized_state_restores_in_a_fresh_instance(request, fmu):
    """State serialised from one instance and deserialised into a new one continues
    bit-identically (both FMI versions)."""
    path = request.getfixturevalue(fmu)
    with _plant(path) as a:
        _, t = _run_fmpy(a, 50)
        state = a.fmi.get_fmu_state()
        data = a.fmi.serialize_fmu_state(state)
        a.fmi.free_fmu_state(state)
        first, _ = _run_fmpy(a, 100, t0=t)
    with _plant(path, name="other") as b:
        state = b.fmi.deserialize_fmu_state(data)
        b.fmi.set_fmu_state(state)
        b.fmi.free_fmu_state(state)
        assert _state_time(data) == pytest.approx(0.05, abs=1e-12)
        second, _ = _run_fmpy(b, 100, t0=t)
    np.testing.assert_array_equal(first, second)


def test_two_fresh_instances_are_bit_identical(plant_fmu_path):
    """Two fresh FMU instances with the same inputs give identical outputs."""
    with _plant(plant_fmu_path) as a:
        first, _ = _run_fmpy(a, 100)
    with _plant(plant_fmu_path) as b:
        second, _ = _run_fmpy(b, 100)
    np.testing.assert_array_equal(first, second)


def test_parameters_reach_the_model(plant_fmu_path):
    """A 10 kg payload raises the standing vertical force by 10 kg × g (1 %)."""
    forces = []
    for payload in (0.0, 10.0):
        with _plant(plant_fmu_path, {"payload_mass": payload}) as c:
            y = _run_fmpy(c, 500)[0][-1]
            forces.append(y[42] + y[43])
    assert forces[1] - forces[0] == pytest.approx(98.1, rel=0.01)


def test_sliver_step(plant_fmu_path):
    """A 1e-14 s communication step is accepted and the next regular step continues."""
    with _plant(plant_fmu_path) as c:
        c.do_step(0.0, 1e-3)
        c.do_step(1e-3, 1e-14)
        c.do_step(1e-3 + 1e-14, 1e-3)
        c.read_outputs()
        flags = c.y[N_REAL_OUTPUTS:]
        assert not flags[2]


@pytest.mark.parametrize("params, name", [
    ({"body_mass": -1.0}, "body_mass"),
    ({"stair_rise": 0.0, "terrain": "stairs"}, "stair_rise"),
    ({"dart_step": 0.0}, "dart_step"),
    ({"base": "hanging"}, "base"),
    ({"q0[3]": 3.0}, r"q0\[3\]"),
])
@pytest.mark.parametrize("fmu, fmi", [("plant_fmu_path", "fmi2"), ("plant3_fmu_path", "fmi3")])
def test_bad_parameter_fails_initialisation_naming_it(request, fmu, fmi, params, name):
    """A bad parameter (for FMI 3 also an element of an array parameter) makes
    initialisation fail; the categorised error log names it."""
    with pytest.raises(FMIStatusError) as info, _plant(request.getfixturevalue(fmu), params):
        pass
    assert info.value.function == f"{fmi}ExitInitializationMode"
    ours = [(s, c, m) for s, c, m in info.value.log if c == "logStatusError"]
    assert ours and ours[0][0] == 3
    assert re.search(name, ours[0][2])


def test_fixed_parameter_cannot_change_after_initialisation(plant_fmu_path):
    """Setting body_mass after initialisation is refused with a message naming it."""
    with _plant(plant_fmu_path) as c, pytest.raises(FMIStatusError, match="body_mass"):
        c.set_start({"body_mass": 80.0})


_EXIT_SCRIPT = textwrap.dedent("""
    import sys
    import numpy as np
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi2 import FMU2Slave
    path = sys.argv[1]
    md = read_model_description(path)
    vr_tau = [v.valueReference for v in md.modelVariables if v.name.startswith("tau[")]
    for i in range(3):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                        modelIdentifier="ExoPlant", instanceName=f"p{i}")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        if sys.argv[2] == "bad":
            vr = [v.valueReference for v in md.modelVariables if v.name == "body_mass"]
            fmu.setReal(vr, [-1.0])
            fmu.enterInitializationMode()
            try:
                fmu.exitInitializationMode()
            except FMICallException as exc:
                print(f"p{i}: {exc.function} status {exc.status}", flush=True)
            else:
                print(f"p{i}: no error", flush=True)
        else:  # any failure here raises: a traceback and exit status 1
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            for k in range(20):
                fmu.setReal(vr_tau, [1.0] * 10)
                fmu.doStep(k * 1e-3, 1e-3)
            s = fmu.getFMUState()
            fmu.setFMUState(s)
            fmu.freeFMUState(s)
            fmu.terminate()
            print(f"p{i}: ok", flush=True)
        fmu.freeInstance()
    import plant_fmu
    print(plant_fmu.__file__, flush=True)
""")


@pytest.mark.parametrize("mode", ["ok", "bad"])
def test_processes_using_the_fmu_exit_cleanly(plant_fmu_path, tmp_path, mode):
    """Five fmpy processes (3 instances each) all exit 0 running the FMU's bundled plant_fmu
    copy, every instance either stepping, saving and restoring its state and terminating
    ("ok") or, with body_mass = -1, failing fmi2ExitInitializationMode with fmi2Fatal
    ("bad")."""
    # pythonfmu 0.7's binary reports any exception raised in a callback as fmi2Fatal (4)
    expected = [f"p{i}: ok" if mode == "ok" else f"p{i}: fmi2ExitInitializationMode status 4"
                for i in range(3)]
    for _ in range(5):
        r = subprocess.run([sys.executable, "-c", _EXIT_SCRIPT, str(plant_fmu_path), mode],
                           capture_output=True, text=True, cwd=tmp_path)
        assert r.returncode == 0, r.stderr[-2000:]
        lines = r.stdout.strip().splitlines()
        assert lines[:-1] == expected, r.stdout[-2000:]
        assert "resources" in lines[-1]


def test_outputs_in_initialization_mode_and_stairs_parameters(plant_fmu_path):
    """Outputs read in Initialization Mode equal the plain class's reset outputs for the same
    (stairs, start_x) parameters; the ankle sits l_fh above the second step."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    md = read_model_description(str(plant_fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(plant_fmu_path)),
                    modelIdentifier="ExoPlant", instanceName="init")
    fmu.instantiate()
    try:
        fmu.setupExperiment(startTime=0.0)
        fmu.setString([vr["terrain"]], ["stairs"])
        fmu.setInteger([vr["stair_count"]], [3])
        fmu.setReal([vr["stair_rise"], vr["stair_run"], vr["stair_start"], vr["start_x"]],
                    [0.12, 0.35, 0.5, 0.975])
        fmu.enterInitializationMode()
        y = np.array(fmu.getReal([vr[v.name] for v in VARIABLES[:N_REAL_OUTPUTS]]))
        fmu.exitInitializationMode()
        fmu.terminate()
    finally:
        fmu.freeInstance()
    plant = ExoPlant(terrain="stairs", stair_count=3, stair_rise=0.12, stair_run=0.35,
                     stair_start=0.5)
    plant.reset(position=(0.975, 0.0))
    np.testing.assert_array_equal(y, plant.output_vector())
    assert y[52] == pytest.approx(0.24 + plant.params.l_fh, abs=1e-12)  # ankle_right z


def test_external_force_input_reaches_the_pelvis(plant_fmu_path):
    """F_ext[3] = -150 N through the FMU raises the standing vertical force by 150 N (1 %)."""
    totals = []
    for push in (0.0, -150.0):
        with _plant(plant_fmu_path) as c:
            for k in range(800):
                c.u[:10] = _pd(c.y)
                c.u[10:] = (0.0, 0.0, push)
                c.write_inputs()
                c.do_step(k * 1e-3, 1e-3)
                c.read_outputs()
            totals.append(c.y[42] + c.y[43])
    assert totals[0] - totals[1] == pytest.approx(-150.0, rel=0.01)


def test_serialized_state_with_actuators_in_flight_restores_bit_identically(plant_fmu_path):
    """The harmonic-drive preset through fmpy (3 ms delay, lag, encoders, noise): a state
    serialised mid-walk and restored into a fresh instance continues bit for bit."""
    from plant_fmu.actuators import preset_parameters

    params = {**preset_parameters("harmonic-drive"), "actuation_delay": 3e-3}
    with _plant(plant_fmu_path, params) as a:
        _, t = _run_fmpy(a, 50)
        state = a.fmi.get_fmu_state()
        data = a.fmi.serialize_fmu_state(state)
        a.fmi.free_fmu_state(state)
        first, _ = _run_fmpy(a, 100, t0=t)
    with _plant(plant_fmu_path, params, name="other") as b:
        state = b.fmi.deserialize_fmu_state(data)
        b.fmi.set_fmu_state(state)
        b.fmi.free_fmu_state(state)
        second, _ = _run_fmpy(b, 100, t0=t)
    np.testing.assert_array_equal(first, second)
    q, q_true = first[:, 0:10], first[:, 62:72]
    assert np.abs(q - q_true).max() > 0.0  # the encoders really quantise

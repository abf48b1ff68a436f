"""Time stepping of the plain plant class: exact sub-steps, state save/restore, determinism,
divergence detection and input validation."""

import subprocess
import sys

import numpy as np
import pytest

from plant_fmu.errors import DivergenceError, ParameterError
from plant_fmu.outputs import N_REAL_OUTPUTS
from plant_fmu.params import ExoParams
from plant_fmu.plant import ExoPlant
from plant_fmu.state import PlantState

from .helpers import KD, KP, hold


def _settled(**kw) -> ExoPlant:
    plant = ExoPlant(**kw)
    hold(plant, np.array(plant.params.q0), 0.2)
    return plant


def _run(plant: ExoPlant, n: int, h: float = 1e-3) -> np.ndarray:
    """n steps of PD + a sinusoidal knee torque; the stacked outputs (n, N_REAL_OUTPUTS)."""
    q0 = np.array(plant.params.q0)
    out = np.empty((n, N_REAL_OUTPUTS))
    for k in range(n):
        y = plant.output_vector()
        tau = KP * (q0 - y[0:10]) - KD * y[10:20]
        tau[2] += 20.0 * np.sin(10.0 * plant.time)
        plant.set_torques(tau)
        plant.advance(h)
        out[k] = plant.output_vector()
    return out


def test_long_step_equals_repeated_dart_steps():
    """advance(10 dt) is bit-identical to ten advance(dt) with the same held torque."""
    a, b = _settled(), _settled()
    tau = np.linspace(-5, 5, 10)
    a.set_torques(tau)
    b.set_torques(tau)
    a.advance(10e-3)
    for _ in range(10):
        b.advance(1e-3)
    np.testing.assert_array_equal(a.output_vector(), b.output_vector())
    assert a.time == pytest.approx(b.time, abs=1e-15)
    np.testing.assert_array_equal(a.save_state().positions, b.save_state().positions)


def test_remainder_step_is_honoured():
    """advance(2.5 dt) = two dt steps + one 0.5 dt step, and time moves by exactly h."""
    a, b = _settled(), _settled()
    t0 = a.time
    a.advance(2.5e-3)
    b.advance(1e-3)
    b.advance(1e-3)
    b.advance(0.5e-3)
    np.testing.assert_array_equal(a.save_state().positions, b.save_state().positions)
    assert a.time == t0 + 2.5e-3


def test_sliver_step_moves_time_and_positions_consistently():
    """A 1e-14 s sliver advances time by exactly 1e-14 s and q by at most |dq|·1e-14."""
    plant = _settled()
    y0 = plant.output_vector().copy()
    t0 = plant.time
    plant.advance(1e-14)
    assert plant.time == t0 + 1e-14
    dq_bound = np.abs(y0[10:20]) * 1e-14 + 1e-15
    assert np.all(np.abs(plant.output_vector()[0:10] - y0[0:10]) <= dq_bound)
    plant.advance(1e-3)  # and the simulation goes on normally
    assert not plant.output_flags()[2]


def test_zero_and_sliver_steps_keep_the_contact_outputs():
    """advance(0) changes nothing; a 1e-14 s sliver keeps the last step's contact forces."""
    plant = _settled()
    before = plant.output_vector().copy()
    plant.advance(0.0)
    np.testing.assert_array_equal(plant.output_vector(), before)
    plant.advance(1e-14)
    after = plant.output_vector()
    np.testing.assert_array_equal(after[42:50], before[42:50])  # F_z, CoPs, ZMP
    assert after[42] + after[43] > 0.9 * plant.total_mass * plant.gravity


def test_save_restore_continuation_is_bit_identical():
    """Saving, running 300 steps, restoring and running them again gives identical outputs."""
    plant = _settled()
    state = plant.save_state()
    first = _run(plant, 300)
    plant.restore_state(state)
    second = _run(plant, 300)
    np.testing.assert_array_equal(first, second)


def test_restore_into_a_fresh_plant_is_bit_identical():
    """A state serialised to bytes and restored into a new plant continues identically."""
    plant = _settled()
    data = plant.save_state().to_bytes()
    first = _run(plant, 300)
    other = ExoPlant()
    other.restore_state(PlantState.from_bytes(data))
    second = _run(other, 300)
    np.testing.assert_array_equal(first, second)


def test_two_fresh_runs_are_bit_identical():
    """Two fresh plants with the same inputs give bit-identical outputs."""
    np.testing.assert_array_equal(_run(ExoPlant(), 500), _run(ExoPlant(), 500))


_SCRIPT = """
import hashlib, numpy as np
from plant_fmu.plant import ExoPlant
from tests.plant_fmu.test_plant_stepping import _run
print(hashlib.sha256(_run(ExoPlant(), 500).tobytes()).hexdigest())
"""


def test_fresh_runs_in_separate_processes_are_bit_identical():
    """Two separate Python processes produce the same output hash for the same inputs."""
    hashes = {subprocess.run([sys.executable, "-c", _SCRIPT], capture_output=True, text=True,
                             check=True).stdout.strip() for _ in range(2)}
    assert len(hashes) == 1


def test_divergence_raises_naming_time_and_joint():
    """An absurd knee torque on an unlimited actuator raises DivergenceError for joint 3."""
    plant = ExoPlant(ExoParams(tau_max=(1e9,) * 10), base="fixed")
    tau = np.zeros(10)
    tau[2] = 1e7
    plant.set_torques(tau)
    with pytest.raises(DivergenceError, match=r"joint 3") as info:
        plant.advance(0.1)
    assert info.value.joint == 3
    assert 0.0 < info.value.time <= 0.1


def test_torques_saturate_at_tau_max():
    """A torque beyond tau_max acts like tau_max (actuator saturation)."""
    a, b = ExoPlant(base="fixed"), ExoPlant(base="fixed")
    big = np.zeros(10)
    big[2] = 1e4
    lim = big.copy()
    lim[2] = a.params.tau_max[2]
    a.set_torques(big)
    b.set_torques(lim)
    a.advance(5e-3)
    b.advance(5e-3)
    np.testing.assert_array_equal(a.output_vector(), b.output_vector())


@pytest.mark.parametrize("kw, name", [
    ({"base": "hanging"}, "base"), ({"terrain": "ice"}, "terrain"),
    ({"terrain": "stairs", "stair_rise": 0.0}, "stair_rise"),
    ({"terrain": "stairs", "stair_count": 0}, "stair_count"),
    ({"dart_step": 0.0}, "dart_step"), ({"dart_step": -1e-3}, "dart_step"),
])
def test_bad_parameters_name_themselves(kw, name):
    """A bad constructor argument raises ParameterError whose message names it."""
    with pytest.raises(ParameterError, match=name):
        ExoPlant(**kw)


def test_bad_inputs_are_rejected():
    """NaN torques name the joint; negative steps and bad postures are refused."""
    plant = ExoPlant()
    tau = np.zeros(10)
    tau[6] = np.nan
    with pytest.raises(ValueError, match=r"tau\[7\]"):
        plant.set_torques(tau)
    with pytest.raises(ValueError, match="step size"):
        plant.advance(-1e-3)
    q = np.array(plant.params.q0)
    q[7] = 5.0
    with pytest.raises(ParameterError, match=r"q0\[8\]"):
        plant.reset(q)


def test_rates_are_consistent_with_the_states():
    """ddq = Δdq/dt exactly over a DART step (semi-implicit Euler), and dq and pelvis_vel
    match the finite differences of q and pelvis_pos to O(dt)."""
    plant = ExoPlant(ExoParams(), base="floating")
    q0 = np.array(plant.params.q0)
    hold(plant, q0, 0.05)
    plant.set_torques(np.full(10, 15.0))  # a kick, so that rates are not ~0
    plant.advance(1e-3)
    a = plant.outputs()
    plant.advance(1e-3)
    b = plant.outputs()
    np.testing.assert_allclose(b.ddq, (b.dq - a.dq) / 1e-3, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose((b.q - a.q) / 1e-3, b.dq, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose((b.pelvis_pos - a.pelvis_pos) / 1e-3, b.pelvis_vel,
                               rtol=0.05, atol=2e-3)


@pytest.mark.parametrize("base", ["floating", "fixed"])
def test_fast_paths_match_dart_queries(base):
    """The torque slices land on the right DART DOFs and pelvis_vel equals
    BodyNode.getLinearVelocity to rounding (the plant's shortcuts are exact)."""
    plant = ExoPlant(base=base)
    tau = np.arange(1.0, 11.0)
    plant.set_torques(tau)
    np.testing.assert_array_equal(plant._cmd[plant.model.dof_index], tau)
    plant.advance(0.02)
    np.testing.assert_allclose(plant.outputs().pelvis_vel,
                               plant.model.bodies["pelvis"].getLinearVelocity(),
                               rtol=1e-12, atol=1e-15)

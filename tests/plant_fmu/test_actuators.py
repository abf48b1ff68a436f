"""The hardware-like joint (plant_fmu.actuators, plant_fmu.drive) against numbers the code did
not make: friction statics and dynamics from DART's mass matrix, the lag's exponential, the
delay's shift, the encoder's 2π/2^bits, the DC-motor line, noise statistics and exact state
save/restore."""

import math

import numpy as np
import pytest

from plant_fmu.actuators import PRESETS, ActuatorParams, preset_parameters
from plant_fmu.drive import Drive, Sensors, cell_loads
from plant_fmu.errors import ParameterError
from plant_fmu.params import ExoParams
from plant_fmu.plant import ExoPlant
from plant_fmu.state import PlantState

DT = 1e-3  # [s] DART step
ZERO = np.zeros(10)


def _fixed(act: ActuatorParams, **kw: object) -> ExoPlant:
    p = ExoPlant(base="fixed", actuators=act, **kw)
    p.reset(q0=ZERO)
    return p


def _tau(j: int, value: float) -> np.ndarray:
    t = np.zeros(10)
    t[j] = value
    return t


@pytest.mark.parametrize("tau", [3.0, 8.0])
def test_coulomb_friction_holds_below_and_accelerates_by_the_excess_above(tau: float) -> None:
    """Below tau_c the joint does not move; above, q̈ = (τ − g − τ_c)/M_ii (others locked)."""
    tau_c = 5.0  # [N·m]
    fric = tuple(tau_c if j == 0 else 1e5 for j in range(10))  # the other joints stick
    p = _fixed(ActuatorParams(coulomb_friction=fric))
    s, d = p._skel, int(p._idx[0])
    M_ii = float(s.getMassMatrix()[d, d])
    g_i = float(s.getGravityForces()[d])
    p.set_torques(_tau(0, tau))
    p.advance(DT)
    o = p.outputs()
    excess = tau - g_i - tau_c
    if excess <= 0.0:
        assert abs(o.q_true[0]) < 1e-12 and abs(o.dq_true[0]) < 1e-9
    else:
        assert o.ddq_true[0] == pytest.approx(excess / M_ii, rel=1e-6)
    assert np.abs(o.q_true[1:]).max() < 1e-12


def test_torque_lag_reaches_63_percent_at_one_time_constant() -> None:
    """First-order lag: a torque step reaches 1 − e^-1 = 63.2 % (±2 %) at t = T."""
    T = 0.02  # [s]
    p = _fixed(ActuatorParams(torque_time_constant=T))
    p.set_torques(_tau(0, 10.0))
    for _ in range(round(T / DT)):
        p.advance(DT)
    assert p.outputs().tau_applied[0] / 10.0 == pytest.approx(1.0 - math.exp(-1.0), rel=0.02)


def test_actuation_delay_shifts_the_torque_by_exactly_its_steps() -> None:
    """With a delay of n DART steps the joint torque is the undelayed one n steps later,
    bit for bit, and zero before."""
    n = 3
    cmd = [np.sin(0.37 * k + np.arange(10)) * 20.0 for k in range(40)]
    out = {}
    for delay in (0.0, n * DT):
        p = _fixed(ActuatorParams(actuation_delay=delay, torque_time_constant=0.005))
        taus = []
        for u in cmd:
            p.set_torques(u)
            p.advance(DT)
            taus.append(p.outputs().tau_applied)
        out[delay] = np.array(taus)
    assert np.array_equal(out[n * DT][n:], out[0.0][:-n])
    assert not out[n * DT][:n].any()


def _split_walk(act: ActuatorParams, parts: tuple[float, ...]) -> list:
    """40 periods of 1 ms with a varying command, each period taken as FMU steps of
    ``parts`` [s] (summing to 1 ms), as event location splits a step; the outputs at
    the end of each period."""
    p = _fixed(act)
    out = []
    for k in range(40):
        p.set_torques(np.sin(0.37 * k + np.arange(10)) * 20.0)
        for h in parts:
            p.advance(h)
        out.append(p.outputs())
    return out


def test_a_split_step_keeps_the_delay_and_the_encoder_period() -> None:
    """A 1 ms step taken as 0.3 + 0.7 ms (or 0.999 + 0.001 ms) parts, as event location
    does, moves the command delay line once per 1 ms period and differences the encoders
    over the period, not over a part: the delivered torque equals the unsplit run's (to
    rounding: the update τ += (u_d - τ) runs once per part), and the measured velocity and
    acceleration stay what backward differences over 1 ms give (|ddq| of the same order as
    unsplit: a difference over the 1 µs part would be ~1000 times it)."""
    act = ActuatorParams(actuation_delay=2 * DT, torque_time_constant=0.0,
                         encoder_bits=(14,) * 10)
    whole = _split_walk(act, (DT,))
    for parts in ((0.3e-3, 0.7e-3), (0.999e-3, 1e-6)):
        split = _split_walk(act, parts)
        for a, b in zip(whole, split, strict=True):
            np.testing.assert_allclose(b.tau_applied, a.tau_applied, rtol=0, atol=1e-12)
        prev = split[0].q
        for o in split[1:]:
            assert np.allclose(o.dq, (o.q - prev) / DT, rtol=0, atol=1e-6)
            prev = o.q
        big = max(np.abs(o.ddq).max() for o in whole)
        assert max(np.abs(o.ddq).max() for o in split) < 3.0 * big


def test_actuation_delay_must_be_whole_dart_steps() -> None:
    """A delay that is not a whole number of DART steps is a ParameterError naming it."""
    with pytest.raises(ParameterError, match="actuation_delay"):
        _fixed(ActuatorParams(actuation_delay=1.5e-3))


def test_encoder_quantises_to_two_pi_over_two_to_the_bits_and_differences() -> None:
    """Measured angles are whole multiples of 2π/2^bits within half a step of the truth, and
    the measured velocity is their backward difference over the DART step."""
    bits = (10, 12, 14, 16, 18, 20, 12, 12, 12, 12)
    p = _fixed(ActuatorParams(encoder_bits=bits))
    lsb = 2 * np.pi / 2.0 ** np.array(bits)
    prev = p.outputs().q.copy()
    for k in range(60):
        p.set_torques(np.full(10, 30.0 * np.sin(0.1 * k)))
        p.advance(DT)
        o = p.outputs()
        steps = o.q / lsb
        assert np.allclose(steps, np.round(steps), atol=1e-6)
        assert np.all(np.abs(o.q - o.q_true) <= lsb / 2 + 1e-12)
        assert np.allclose(o.dq, (o.q - prev) / DT, rtol=0, atol=1e-9)
        prev = o.q.copy()


def test_encoder_acceleration_is_the_velocity_difference_over_the_dart_step() -> None:
    """With an encoder the measured acceleration is the backward difference of the measured
    velocity over the DART step, to the bit: a law stepping at the DART step that
    differences ``dq`` itself (``estimate_ddy``, as the harmonic-drive tuning does) sees
    the same numbers as one reading ``ddq``."""
    p = _fixed(ActuatorParams(encoder_bits=(14,) * 10))
    prev = p.outputs().dq.copy()
    for k in range(60):
        p.set_torques(np.full(10, 30.0 * np.sin(0.1 * k)))
        p.advance(DT)
        o = p.outputs()
        assert np.array_equal(o.ddq, (o.dq - prev) / DT)
        prev = o.dq.copy()


@pytest.mark.parametrize("speed_fraction", [0.0, 0.5, 1.0])
def test_torque_speed_line_at_three_speeds(speed_fraction: float) -> None:
    """The DC-motor line: the torque available in the direction of motion is
    tau_max (1 − ω/ω0); against the motion it is tau_max (capped)."""
    w0 = 4.0  # [rad/s]
    tmax = ExoParams().tau_max
    d = Drive(ActuatorParams(no_load_speed=(w0,) * 10), tmax, DT)
    w = np.full(10, speed_fraction * w0)
    up = d.step(np.full(10, 1e4), w, DT).copy()
    assert up == pytest.approx(np.array(tmax) * (1.0 - speed_fraction), abs=1e-9)
    down = d.step(np.full(10, -1e4), w, DT).copy()
    assert down == pytest.approx(-np.array(tmax), abs=1e-9)


def test_torque_speed_line_holds_in_a_swinging_leg() -> None:
    """On the plant, the delivered torque never exceeds the line at the joint's speed."""
    w0 = 3.0
    p = _fixed(ActuatorParams(no_load_speed=(w0,) * 10))
    tmax = np.array(p.params.tau_max)
    for k in range(300):
        v = p.outputs().dq_true.copy()
        p.set_torques(np.full(10, 1e4 if (k // 100) % 2 == 0 else -1e4))
        p.advance(DT)
        tau = p.outputs().tau_applied
        hi = np.minimum(tmax, tmax * (1.0 - v / w0))
        lo = np.maximum(-tmax, tmax * (-1.0 - v / w0))
        assert np.all(tau <= hi + 1e-9) and np.all(tau >= lo - 1e-9)


def test_load_cells_reproduce_the_centre_of_pressure() -> None:
    """Four bilinear corner loads sum to F and their weighted mean is the CoP."""
    corners = np.array([(-0.12, -0.07), (-0.12, 0.07), (0.12, -0.07), (0.12, 0.07)])
    for cop in ((0.0, 0.0), (0.05, -0.03), (-0.11, 0.069)):
        f = cell_loads(400.0, np.array(cop), corners)
        assert f.sum() == pytest.approx(400.0)
        assert f @ corners / f.sum() == pytest.approx(np.array(cop))


def test_imu_noise_has_the_given_standard_deviation_and_is_seeded() -> None:
    """Attitude noise: std within 5 % of σ over 4000 samples; the same seed repeats it,
    another seed does not."""
    sigma = math.radians(0.5)

    def run(seed: int) -> np.ndarray:
        p = _fixed(ActuatorParams(imu_noise=sigma, noise_seed=seed))
        out = []
        for _ in range(4000):
            p.advance(DT)
            o = p.outputs()
            out.append(o.pelvis_rpy - o.pelvis_rpy_true)
        return np.array(out)

    a, b, c = run(1), run(1), run(2)
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert a.std() == pytest.approx(sigma, rel=0.05)


def _hd() -> tuple[ExoParams, ActuatorParams]:
    pr = dict(PRESETS["harmonic-drive"])
    arm = pr.pop("armature")
    return ExoParams(armature=arm), ActuatorParams(**pr)


def test_save_restore_with_delay_lag_and_noise_in_flight_is_bit_identical() -> None:
    """A plant restored from its serialised state continues bit for bit: delay line, lag,
    encoder history and noise generator included."""
    params, act = _hd()
    p = ExoPlant(params, actuators=act.replace(actuation_delay=3e-3))
    p.reset()

    def run(n: int, k0: int) -> np.ndarray:
        ys = []
        for k in range(k0, k0 + n):
            p.set_torques(np.full(10, 40.0 * np.sin(0.05 * k)))
            p.advance(DT)
            ys.append(p.output_vector().copy())
        return np.array(ys)

    run(50, 0)
    saved = PlantState.from_bytes(p.save_state().to_bytes())
    a = run(50, 50)
    p.restore_state(saved)
    b = run(50, 50)
    assert np.array_equal(a, b)


def test_ideal_plant_measures_exactly() -> None:
    """On the ideal plant every measured output equals its exact twin, bit for bit."""
    p = ExoPlant()
    p.reset()
    for k in range(200):
        p.set_torques(np.full(10, 10.0 * np.sin(0.02 * k)))
        p.advance(DT)
        o = p.outputs()
        for name in ("q", "dq", "ddq", "pelvis_rpy", "cop_right", "cop_left", "zmp"):
            assert np.array_equal(getattr(o, name), getattr(o, f"{name}_true")), name
        assert o.F_z_right == o.F_z_right_true and o.F_z_left == o.F_z_left_true


def test_presets_name_only_fmu_parameters() -> None:
    """Every preset value is an FMU parameter of the plant, and ideal changes nothing."""
    from plant_fmu.fmu_variables import TABLE
    names = set(TABLE.by_name())
    assert preset_parameters("ideal") == {}
    hd = preset_parameters("harmonic-drive")
    assert set(hd) <= names
    assert ActuatorParams.from_parameters(hd).replace().ideal is False
    with pytest.raises(KeyError, match="harmonic-drive"):
        preset_parameters("direct-drive")


def test_sensors_state_round_trips() -> None:
    """The sensors' JSON state restores the readings and the generator exactly."""
    s = Sensors(ActuatorParams(imu_noise=0.01, imu_rate_noise=0.01, force_sensor_noise=2.0), ZERO)
    s.noise()
    st = s.state()
    a = s.noise()
    s.restore(st)
    b = s.noise()
    assert all(np.array_equal(x, y) for x, y in zip(a, b))

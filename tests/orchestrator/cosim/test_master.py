"""The master's coupling semantics, time grid, life cycle and error reporting."""

from __future__ import annotations

import numpy as np
import pytest

from confcheck import ConfigError
from orchestrator.cosim.component import PythonComponent
from orchestrator.cosim.errors import ComponentError, ConnectionCheckError
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.master import Master, MasterConfig

A, H, N = 2.0, 0.1, 30  # loop gain [1/s], step [s], steps


class NegGain(PythonComponent):
    """In-process v = -a·x (a direct-feedthrough block)."""

    def __init__(self, name: str = "ctrl", a: float = A) -> None:
        super().__init__(name, inputs=["x"], outputs=["v"])
        self.a = a

    def step(self, t: float, h: float) -> None:
        self.outputs[0] = -self.a * self.inputs[0]


class Clock(PythonComponent):
    """Outputs the time it is stepped at, and remembers every time it saw."""

    def __init__(self) -> None:
        super().__init__("clock", inputs=[], outputs=["t"])
        self.seen: list[float] = []

    def step(self, t: float, h: float) -> None:
        self.outputs[0] = t
        self.seen.append(t)


def gs_answer(k: np.ndarray) -> np.ndarray:
    """x_k = (1 - a h)^k: the plant steps with u_k = -a x_k."""
    return (1.0 - A * H) ** k


def jacobi_answer(n: int) -> np.ndarray:
    """x_{k+1} = x_k - a h x_{k-1}, x_0 = x_1 = 1 (u_{-1} = 0), by its characteristic roots."""
    r = np.roots([1.0, -1.0, A * H])
    coef = np.linalg.solve(np.vander(r, 2, increasing=True).T, [1.0, 1.0])
    k = np.arange(n + 1)
    return np.real(coef[0] * r[0] ** k + coef[1] * r[1] ** k)


def loop(test_fmus, algorithm: str, gain_fmu: bool) -> np.ndarray:
    plant = FMUComponent("plant", test_fmus["Integrator"])
    ctrl = FMUComponent("ctrl", test_fmus["Gain"]) if gain_fmu else NegGain()
    start = {"plant": {"x0": 1.0}}
    if gain_fmu:
        start["ctrl"] = {"k": -A}
    m = Master([ctrl, plant], ["plant.x -> ctrl.u" if gain_fmu else "plant.x -> ctrl.x",
                               "ctrl.y -> plant.u" if gain_fmu else "ctrl.v -> plant.u"],
               config=MasterConfig(step=H, stop_time=N * H, algorithm=algorithm),
               start_values=start, record=["plant.x"])
    res = m.run()
    assert res.status == "completed", res.reason
    return res.records["plant.x"]


@pytest.mark.parametrize("gain_fmu", [False, True], ids=["python-gain", "fmu-gain"])
def test_gauss_seidel_loop_matches_discrete_answer(test_fmus, gain_fmu):
    """Gauss–Seidel: the integrator steps with the gain's output of the same tick."""
    np.testing.assert_allclose(loop(test_fmus, "gauss-seidel", gain_fmu),
                               gs_answer(np.arange(N + 1)), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("gain_fmu", [False, True], ids=["python-gain", "fmu-gain"])
def test_jacobi_loop_matches_delayed_discrete_answer(test_fmus, gain_fmu):
    """Jacobi: the integrator steps with the gain's output of the previous tick."""
    np.testing.assert_allclose(loop(test_fmus, "jacobi", gain_fmu), jacobi_answer(N),
                               rtol=1e-12, atol=1e-14)


def test_time_grid_is_exact_after_a_million_steps():
    """t_k == t0 + k·h exactly for k up to 10⁶ (accumulating t += h would drift)."""
    h, n, t0 = 1e-3, 1_000_000, 0.5
    clock = Clock()
    res = Master([clock], [], config=MasterConfig(step=h, stop_time=t0 + n * h, start_time=t0),
                 record=[]).run()
    assert res.status == "completed" and res.n_steps == n
    seen = np.array(clock.seen)
    assert len(seen) == n + 1
    np.testing.assert_array_equal(seen, t0 + np.arange(n + 1) * h)
    assert seen[-1] == 1000.5
    acc = t0
    for _ in range(n):
        acc += h
    assert acc != seen[-1]  # the property tested is not trivially true


def test_all_connection_problems_reported_together(test_fmus):
    """Unknown component, unknown variable, wrong causality, type and double feed: one error."""
    osc = FMUComponent("osc", test_fmus["Oscillator"])
    plant = FMUComponent("plant", test_fmus["Integrator"])
    gain = FMUComponent("gain", test_fmus["Gain"])
    with pytest.raises(ConnectionCheckError) as info:
        Master([osc, plant, gain],
               ["nobody.y -> plant.u", "osc.nope -> plant.u", "plant.u -> osc.s",
                "osc.s -> gain.mode", "osc.s -> plant.u", "osc.c -> plant.u", "no-arrow"],
               config=MasterConfig(step=0.1, stop_time=1.0), record=["osc.zz*"])
    text = str(info.value)
    for needle in ("no component named 'nobody'", "has no variable 'nope'",
                   "is a input, not an output", "is a output, not an input",
                   "type mismatch Real -> Integer", "fed twice", "no '->'", "'osc.zz*'"):
        assert needle in text, needle
    assert len(info.value.problems) >= 8 and "\n" not in text
    for c in (osc, plant, gain):
        c.free()


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_boolean_output_widens_into_real_input(test_fmus, algorithm):
    """A Boolean output may feed a Real input (as 0/1); FMU→FMU timing follows the order."""
    osc = FMUComponent("osc", test_fmus["Oscillator"])
    plant = FMUComponent("plant", test_fmus["Integrator"])
    res = Master([osc, plant], ["osc.positive -> plant.u"],
                 config=MasterConfig(step=0.1, stop_time=1.0, algorithm=algorithm),
                 start_values={"osc": {"omega": 1.0}}).run()
    assert res.status == "completed", res.reason
    # positive = [sin(t) > 0] is 0 at t0 and 1 for 0 < t < π. Gauss–Seidel: the integrator
    # (after osc in the order) sees osc's value at t_{k+1}; Jacobi: the value at t_k.
    k = np.arange(11)
    expected = 0.1 * k if algorithm == "gauss-seidel" else 0.1 * np.maximum(k - 1, 0)
    np.testing.assert_allclose(res.records["plant.x"], expected, atol=1e-12)


def test_config_rejects_bad_grid():
    """h <= 0, non-finite times, stop before start and unknown algorithms are ConfigErrors."""
    for kwargs, key in [({"step": 0.0, "stop_time": 1.0}, "master.step"),
                        ({"step": -1e-3, "stop_time": 1.0}, "master.step"),
                        ({"step": float("nan"), "stop_time": 1.0}, "master.step"),
                        ({"step": 1e-3, "stop_time": -1.0}, "master.stop_time"),
                        ({"step": 1e-3, "stop_time": 1.0, "algorithm": "euler"},
                         "master.algorithm")]:
        with pytest.raises(ConfigError) as info:
            MasterConfig(**kwargs)
        assert info.value.key == key


def test_fmu_error_mid_run_stops_with_partial_records(test_fmus):
    """An FMU raising in doStep ends the run with status error, its name, function and time."""
    plant = FMUComponent("plant", test_fmus["Integrator"])
    res = Master([plant], [], config=MasterConfig(step=0.25, stop_time=2.0),
                 start_values={"plant": {"u": 1.0, "fail_at": 0.5}},
                 outputs=["plant.x"]).run()
    assert res.status == "error"
    assert "plant: fmi2DoStep returned" in res.reason and "t = 0.500000 s" in res.reason
    np.testing.assert_array_equal(res.records["plant.x"], [0.0, 0.25, 0.5])


def test_fmu_discard_ends_run_cleanly(test_fmus):
    """fmi2Discard from doStep ends the run (status discarded) with the rows so far."""
    plant = FMUComponent("plant", test_fmus["Integrator"])
    res = Master([plant], [], config=MasterConfig(step=0.25, stop_time=2.0),
                 start_values={"plant": {"u": 1.0, "discard_at": 0.75}},
                 outputs=["plant.x"]).run()
    assert res.status == "discarded" and res.error is None
    assert res.end_time == 0.75 and res.n_steps == 3


def test_stop_signal_ends_run_at_first_nonzero(test_fmus):
    """A stop signal ends the run at the first tick its value is non-zero (status stopped)."""
    osc = FMUComponent("osc", test_fmus["Oscillator"])
    res = Master([osc], [], config=MasterConfig(step=0.1, stop_time=5.0),
                 start_values={"osc": {"omega": 1.0}},
                 stop_signals={"osc.positive": "went positive"}).run()
    assert res.status == "stopped" and res.stop_signal == "osc.positive"
    assert res.end_time == pytest.approx(0.1) and "went positive" in res.reason


class Boom(PythonComponent):
    def __init__(self, at: float, exc: BaseException) -> None:
        super().__init__("boom", inputs=[], outputs=["z"])
        self.at, self.exc = at, exc

    def step(self, t: float, h: float) -> None:
        if t >= self.at:
            raise self.exc
        self.outputs[0] = t


def test_in_process_exception_and_interrupt_free_the_fmu(test_fmus):
    """A raising Python component gives status error; KeyboardInterrupt gives interrupted;
    both terminate and free the FMU (its temporary directory is gone)."""
    for exc, status in ((ValueError("bad"), "error"), (KeyboardInterrupt(), "interrupted")):
        plant = FMUComponent("plant", test_fmus["Integrator"])
        res = Master([Boom(0.3, exc), plant], [], config=MasterConfig(step=0.1, stop_time=1.0),
                     outputs=["plant.x"]).run()
        assert res.status == status
        assert len(res.records) == 3
        assert not __import__("os").path.exists(plant._dir)
        if status == "error":
            assert isinstance(res.error, ComponentError) and "boom at t = 0.3" in res.reason


def test_non_finite_output_is_an_error():
    """A NaN output stops the run with an error naming the variable."""
    class Nan(PythonComponent):
        def __init__(self) -> None:
            super().__init__("src", inputs=[], outputs=["z"])

        def step(self, t: float, h: float) -> None:
            self.outputs[0] = np.nan if t >= 0.2 else 1.0

    res = Master([Nan()], [], config=MasterConfig(step=0.1, stop_time=1.0)).run()
    assert res.status == "error" and "src.z is not finite" in res.reason


def test_stop_request_ends_run_as_interrupted_at_next_tick():
    """A StopRequest set during the run ends it at the next tick with status interrupted."""
    from orchestrator.cosim.interrupt import StopRequest

    request = StopRequest()

    class Requester(PythonComponent):
        def __init__(self) -> None:
            super().__init__("req", inputs=[], outputs=["t"])

        def step(self, t: float, h: float) -> None:
            self.outputs[0] = t
            if t >= 0.5:
                request.requested = True

    res = Master([Requester()], [], config=MasterConfig(step=0.1, stop_time=2.0)).run(
        stop_request=request)
    assert res.status == "interrupted" and res.end_time == pytest.approx(0.5)
    assert "t = 0.600000 s" in res.reason


def test_record_every_thins_rows_keeping_first_and_last():
    """record_every = 3 over 10 steps keeps ticks 0, 3, 6, 9 and the last tick 10."""
    clock = Clock()
    res = Master([clock], [], config=MasterConfig(step=0.1, stop_time=1.0, record_every=3)
                 ).run()
    np.testing.assert_allclose(res.records["time"], [0.0, 0.3, 0.6, 0.9, 1.0], atol=1e-15)
    np.testing.assert_array_equal(res.records["clock.t"], res.records["time"])
    assert len(clock.seen) == 11  # every tick is still computed

"""The engine's FMI client: one status check, errors that carry their data, FMU states."""

from __future__ import annotations

import pickle

import pytest

from orchestrator.cosim.errors import FMIStatusError, LogRecord
from orchestrator.cosim.fmu_component import FMUComponent


def test_status_error_pickles_with_its_data():
    """An FMIStatusError survives a pickle round trip (Dask sends errors back) with its
    component, function, status, time, log records and message."""
    log = (LogRecord(0, "logAll", "fine"), LogRecord(3, "logStatusError", "boom\nline 2"))
    err = FMIStatusError("plant", "fmi2DoStep", 3, 0.25, log)
    back = pickle.loads(pickle.dumps(err))
    assert (back.component, back.function, back.status, back.time, back.log) == \
        ("plant", "fmi2DoStep", 3, 0.25, log)
    assert str(back) == str(err) == ("plant: fmi2DoStep returned fmi2Error at t = 0.250000 s "
                                     "(FMU log: [fmi2Error] boom | line 2)")




def test_failing_step_raises_with_function_time_and_log(test_fmus):
    """A doStep that raises in the FMU gives FMIStatusError naming fmi2DoStep, the step's
    time and the FMU's own error record; the instance is then freed without terminate."""
    with FMUComponent("x", test_fmus["Integrator"]) as c:
        c.bind(["u"], ["x"])
        c.setup(0.0, None)
        c.set_start({"fail_at": 0.2})
        c.initialize()
        with pytest.raises(FMIStatusError) as info:
            for k in range(5):
                c.write_inputs()
                c.do_step(k * 0.1, 0.1)
        err = info.value
        assert (err.component, err.function, err.time) == ("x", "fmi2DoStep", 0.2)
        assert err.status in (3, 4) and c.fmi.state in ("failed", "fatal")
        assert any(r.status >= 3 for r in err.log) and all(isinstance(r, LogRecord)
                                                             for r in err.log)


def test_fmu_state_restores_and_serialises(test_fmus):
    """get/set FMU state rewinds the integrator; serialised bytes restore it in a fresh
    instance."""
    with FMUComponent("a", test_fmus["Integrator"]) as a:
        a.bind(["u"], ["x"])
        a.setup(0.0, None)
        a.initialize()
        a.u[:] = 2.0
        a.write_inputs()
        a.do_step(0.0, 0.5)
        state = a.fmi.get_fmu_state()
        data = a.fmi.serialize_fmu_state(state)
        a.do_step(0.5, 0.5)
        a.read_outputs()
        assert a.y[0] == 2.0
        a.fmi.set_fmu_state(state)
        a.fmi.free_fmu_state(state)
        a.read_outputs()
        assert a.y[0] == 1.0
    with FMUComponent("b", test_fmus["Integrator"]) as b:
        b.bind(["u"], ["x"])
        b.setup(0.0, None)
        b.initialize()
        restored = b.fmi.deserialize_fmu_state(data)
        b.fmi.set_fmu_state(restored)
        b.fmi.free_fmu_state(restored)
        b.read_outputs()
        assert b.y[0] == 1.0

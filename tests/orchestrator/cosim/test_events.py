"""``event_detection``: an FMU's step ends where a Boolean output rises (rollback and
bisection), FMI 3 and FMI 2 alike; off by default; refused where nothing can roll back."""

from __future__ import annotations

import pytest

from confcheck import ConfigError
from orchestrator.cosim.config import MasterConfig
from orchestrator.cosim.events import ITERATIONS
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.master import Master
from tests.fmi3_slaves import build_fmi3_slave

T_EVENT = 0.0123  # [s] when the test FMU's flag rises
H = 1e-3  # [s]


@pytest.fixture(scope="module")
def ramp3(tmp_path_factory: pytest.TempPathFactory):
    """A pythonfmu3 FMU: y = the time reached, hit = y >= T_EVENT; FMU state = its values."""
    return build_fmi3_slave(tmp_path_factory.mktemp("ramp3"), "Ramp3", f"""
        self.y = current_time + step_size
        self.hit = self.y >= {T_EVENT!r}
        self.time = self.y
    """, canGetAndSetFMUState=True)


def _run(fmu, events: bool):
    comp = FMUComponent("fmu", fmu)
    master = Master([comp], [], config=MasterConfig(step=H, stop_time=0.02,
                                                    event_detection=events),
                    outputs=["fmu.*"], record=["fmu.*"])
    return master.run()


def test_event_located_to_h_over_1024(ramp3):
    """With event_detection the flag's rise is located once, within h/1024 after T_EVENT,
    and the run stays on the master's grid (21 rows, t_k = k h)."""
    r = _run(ramp3, True)
    assert r.status == "completed"
    assert len(r.events) == 1 and r.events[0][0] == "fmu"
    t_e = r.events[0][1]
    assert 0.0 <= t_e - T_EVENT < H / 2**ITERATIONS + 1e-15
    assert list(r.records["time"]) == [k * H for k in range(21)]
    assert r.records["fmu.hit"][13] == 1 and r.records["fmu.hit"][12] == 0


def test_off_by_default_locates_nothing(ramp3):
    """Without event_detection no event is located and the outputs are the fixed-step ones."""
    r = _run(ramp3, False)
    assert r.status == "completed" and r.events == ()
    assert r.records["fmu.hit"][13] == 1 and r.records["fmu.hit"][12] == 0


def test_refused_without_fmu_state(tmp_path):
    """event_detection over FMUs that cannot get and set their state is a ConfigError naming
    master.event_detection, before any step."""
    fmu = build_fmi3_slave(tmp_path, "NoState3", "self.hit = True")
    comp = FMUComponent("fmu", fmu)
    try:
        with pytest.raises(ConfigError, match="master.event_detection"):
            Master([comp], [], config=MasterConfig(step=H, stop_time=0.01,
                                                   event_detection=True),
                   outputs=["fmu.*"], record=["fmu.*"])
    finally:
        comp.free()

"""An FMI 3.0 FMU that kills its process mid-run, isolated: the run ends with the same
one-line error as an FMI 2.0 one, naming the FMI 3 call."""

from __future__ import annotations

from pathlib import Path

import pytest

from orchestrator.cosim.single_fmu import simulate_single_fmu
from tests.fmi3_slaves import build_fmi3_slave


@pytest.fixture(scope="module")
def exit3_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A pythonfmu3 FMU whose fmi3DoStep at t = 0.1 s calls ``_exit(3)``."""
    return build_fmi3_slave(tmp_path_factory.mktemp("exit3"), "Exit3", """
        if current_time >= 0.1 - 1e-9:
            os._exit(3)
        self.y = current_time
    """)


def test_isolated_fmi3_exit_is_one_line_naming_fmi3_do_step(exit3_fmu):
    """Isolated, the FMI 3 FMU's _exit(3) in its step at t = 0.1 s ends the run as an error
    'fmu: fmi3DoStep at t = 0.100000 s: the FMU's process exited with status 3'; the
    recorded steps before it are kept."""
    r = simulate_single_fmu(exit3_fmu, stop_time=0.3, step=0.01, isolate=True)
    assert r.status == "error"
    assert str(r.error).splitlines() == [
        "fmu: fmi3DoStep at t = 0.100000 s: the FMU's process exited with status 3"]
    assert len(r.records) == 11 and r.records["fmu.y"][-1] == pytest.approx(0.09)


@pytest.mark.parametrize("isolate", [False, True])
def test_fmi3_discard_ends_the_run_in_fmi3_words(tmp_path, isolate):
    """A pythonfmu3 step that returns False (fmi3Discard) at t = 0.05 s ends the run as
    discarded, in process and isolated, with a reason naming fmi3DoStep; rows before kept."""
    fmu = build_fmi3_slave(tmp_path, "Stop3", """
        if current_time >= 0.05 - 1e-9:
            return False
        self.y = current_time
    """)
    r = simulate_single_fmu(fmu, stop_time=0.3, step=0.01, isolate=isolate)
    assert r.status == "discarded"
    assert r.reason.startswith("fmu: fmi3DoStep returned fmi3Discard") and "0.050000 s" in r.reason
    assert len(r.records) == 6

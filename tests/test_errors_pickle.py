"""Our exceptions survive pickling (a run's error raised in a Dask worker comes back as itself)."""

import pickle

import pytest

from confcheck import ConfigError
from controller.errors import ControllerError, PlanningError
from orchestrator.exo.report.errors import ReportError
from plant_fmu.errors import DivergenceError, ParameterError


@pytest.mark.parametrize("exc", [
    ConfigError("gait.T_d", "must be < T_c"),
    ControllerError("y[3] = nan is not finite", time=0.25, joint=3),
    PlanningError("right ankle unreachable by 1.2 mm", time=5.3),
    PlanningError("no steps"),
    ParameterError("body_mass", -1.0, "must be > 0"),
    DivergenceError(0.006, 2, 1e9, "velocity"),
    ReportError("results/x", "no such directory"),
])
def test_error_round_trips_through_pickle(exc):
    """pickle.loads(pickle.dumps(e)) has the same type, message and carried data."""
    back = pickle.loads(pickle.dumps(exc))
    assert type(back) is type(exc)
    assert str(back) == str(exc)
    assert vars(back) == vars(exc)

"""Run one FMU alone under the master with constant inputs (what ``fmpy simulate`` does)."""

from __future__ import annotations

import os
from collections.abc import Collection, Mapping, Sequence

from confcheck import ConfigError
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.interrupt import StopRequest
from orchestrator.cosim.isolated import ChildLimits
from orchestrator.cosim.master import Master, MasterConfig, RunResult

__all__ = ["default_experiment", "simulate_single_fmu"]


def default_experiment(fmu: FMUComponent) -> tuple[float, float | None, float | None]:
    """Return ``(start_time, stop_time, step_size)`` [s] of the FMU's DefaultExperiment."""
    de = fmu.model_description.defaultExperiment

    def num(v: object) -> float | None:
        return None if v in (None, "") else float(v)  # type: ignore[arg-type]

    if de is None:
        return 0.0, None, None
    return num(de.startTime) or 0.0, num(de.stopTime), num(de.stepSize)


def simulate_single_fmu(path: str | os.PathLike[str], *, stop_time: float | None = None,
                        step: float | None = None,
                        start_values: Mapping[str, object] | None = None,
                        record: Sequence[str] | None = None, algorithm: str = "gauss-seidel",
                        name: str = "fmu", stop_request: StopRequest | None = None,
                        isolate: bool | None = False, trusted: Collection[str] = (),
                        limits: ChildLimits | None = None, step_timeout: float = 60.0
                        ) -> RunResult:
    """Simulate a single FMU with constant inputs and record its outputs.

    Parameters
    ----------
    path : str or os.PathLike
        FMI 2.0 or 3.0 Co-Simulation FMU.
    stop_time : float, optional
        End time [s]; default the FMU's DefaultExperiment stopTime, else 1 s.
    step : float, optional
        Communication step [s]; default its stepSize, else stop_time / 500.
    start_values : mapping of str to object, optional
        Parameters and start values (inputs stay at these constants) by variable name.
    record : sequence of str, optional
        Variable names or glob patterns (without the component prefix); default all
        numeric outputs.
    name : str
        Instance name; recorded columns are named ``<name>.<variable>``.
    stop_request : StopRequest, optional
        Ends the run as ``interrupted`` when set.
    isolate, trusted, limits, step_timeout
        In process or in a child process: see :func:`orchestrator.cosim.open_fmu.open_fmu`
        (default: in process).

    Returns
    -------
    RunResult
        See :class:`orchestrator.cosim.master.RunResult` (never raises for failures during the
        run; check ``status``).

    Raises
    ------
    ConfigError
        Bad stop time or step.
    orchestrator.cosim.fmu_archive.FMUArchiveError, ComponentError, ConnectionCheckError
        Not a usable FMU, or unknown start-value / record names.
    """
    from orchestrator.cosim.open_fmu import open_fmu
    fmu = open_fmu(name, path, isolate=isolate, trusted=trusted, limits=limits,
                   step_timeout=step_timeout)
    try:
        t0, de_stop, de_step = default_experiment(fmu)
        stop = stop_time if stop_time is not None else (de_stop if de_stop is not None
                                                        else t0 + 1.0)
        if step is None:
            step = de_step if de_step is not None else (stop - t0) / 500
        if step is None or not step > 0:
            raise ConfigError("step", f"must be > 0 s, got {step!r}")
        config = MasterConfig(step=step, stop_time=stop, start_time=t0, algorithm=algorithm)
        patterns = [f"{name}.{p}" for p in record] if record is not None else None
        master = Master([fmu], [], config=config, start_values={name: dict(start_values or {})},
                        outputs=[f"{name}.*"] if record is None else patterns or [],
                        record=patterns)
    except BaseException:
        fmu.free()
        raise
    return master.run(stop_request=stop_request)

"""Run a scenario and write its results: ``results.csv``, ``summary.json``, figures."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.cosim.files import write_json
from orchestrator.cosim.interrupt import StopRequest
from orchestrator.cosim.master import RunResult
from orchestrator.cosim.recording import write_results
from orchestrator.exo.scenario.build import build_system
from orchestrator.exo.scenario.config import Scenario
from orchestrator.exo.scenario.extensions import PostContext, extensions
from orchestrator.exo.scenario.metrics import exact_view, summarize
from orchestrator.exo.scenario.record import SCENARIO_FILE, scenario_record

__all__ = ["ScenarioResult", "run_scenario", "write_outputs"]


@dataclass(kw_only=True)
class ScenarioResult:
    """A finished (or stopped) scenario run.

    Attributes
    ----------
    scenario : Scenario
    result : RunResult
        The master's result (records, status, error).
    summary : dict
        The ``summary.json`` content.
    plan, params
        The gait plan and nominal model (``None`` where not used).
    plant_start : dict
        Start values / parameters given to the plant FMU, by variable name.
    """

    scenario: Scenario
    result: RunResult
    summary: dict[str, Any]
    plan: Any
    params: Any
    plant_start: dict[str, Any] = field(default_factory=dict)


def run_scenario(scenario: Scenario, *, progress: Callable[[int, int], None] | None = None,
                 stop_request: StopRequest | None = None) -> ScenarioResult:
    """Build the system, run it and summarise; never raises for failures *during* the run.

    Parameters
    ----------
    scenario : Scenario
    progress : callable, optional
        ``progress(done_steps, total_steps)``, called every 100 communication steps.
    stop_request : StopRequest, optional
        Ends the run as ``interrupted`` when set (see :mod:`orchestrator.cosim.interrupt`).

    Raises
    ------
    ConfigError, OSError, FMUArchiveError, ConnectionCheckError, PlanningError
        Before the run: the scenario cannot be assembled.
    """
    built = build_system(scenario)
    try:
        master = built.system.master(built.config)
    except BaseException:
        built.system.free()
        raise
    total = built.config.n_steps
    cb = None if progress is None else (lambda k: progress(k, total))
    wall0 = time.perf_counter()
    result = master.run(progress=cb, progress_every=100, stop_request=stop_request)
    wall = time.perf_counter() - wall0
    exact = exact_view(result.records)  # one copy for the summary and the extensions
    summary = summarize(scenario=scenario, result=result, plan=built.plan,
                        params=built.params, wall_time=wall, records=exact)
    ctx = PostContext(scenario=scenario, records=exact, summary=summary, out_dir=None,
                      plan=built.plan, params=built.params)
    for ext in extensions().values():
        if ext.summarize is not None:
            summary.update(ext.summarize(ctx))
    return ScenarioResult(scenario=scenario, result=result, summary=summary,
                          plan=built.plan, params=built.params,
                          plant_start=dict(built.system.start_values.get("plant", {})))


def write_outputs(sr: ScenarioResult, out_dir: Path | None = None) -> Path:
    """Write ``results.csv``, ``summary.json`` and ``scenario.json``
    (:mod:`.record`), then run the post-processing hooks.

    Figures are written only when ``[output] figures`` is true; a failing figure hook does
    not lose the results (its error is recorded in ``summary.json`` as ``figure_error``).

    Returns
    -------
    pathlib.Path
        The output directory.
    """
    out = Path(out_dir) if out_dir is not None else sr.scenario.output.dir
    out.mkdir(parents=True, exist_ok=True)
    write_results(out, sr.result.records, sr.scenario.output.format)
    _write_summary(out, sr.summary)
    write_json(out / SCENARIO_FILE, scenario_record(sr.scenario, sr.plant_start, sr.plan))
    if sr.scenario.output.figures and len(sr.result.records) > 1:
        ctx = PostContext(scenario=sr.scenario, records=exact_view(sr.result.records),
                          summary=sr.summary, out_dir=out, plan=sr.plan, params=sr.params)
        for ext in extensions().values():
            if ext.postprocess is None:
                continue
            try:
                ext.postprocess(ctx)
            except Exception as exc:  # noqa: BLE001 (figures must never lose the results)
                sr.summary.setdefault("figure_error", f"{ext.name}: {exc}")
                _write_summary(out, sr.summary)
    return out


def _write_summary(out: Path, summary: dict[str, Any]) -> None:
    write_json(out / "summary.json", summary)

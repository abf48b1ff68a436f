"""Scenarios: a plant FMU + a reference (gait planner or CSV) + a joint controller.

``load_scenario(path, overrides)`` reads a TOML file into a frozen :class:`Scenario`;
``run_scenario(scenario)`` assembles the components and connections
(:mod:`.build`), runs the master and computes the summary (:mod:`.metrics`);
``write_outputs`` writes ``results.csv``, ``summary.json`` and figures. Other parts add
components (e.g. a balance stabiliser), TOML sections and post-processing through
:mod:`.extensions`.
"""

from orchestrator.exo.scenario.config import Scenario, load_scenario, scenario_from_mapping
from orchestrator.exo.scenario.extensions import Extension, register_extension
from orchestrator.exo.scenario.runner import ScenarioResult, run_scenario, write_outputs
from orchestrator.exo.scenario.system import SystemBuilder

__all__ = [
           "Extension",
           "Scenario",
           "ScenarioResult",
           "SystemBuilder",
           "load_scenario",
           "register_extension",
           "run_scenario",
           "scenario_from_mapping",
           "write_outputs",
]

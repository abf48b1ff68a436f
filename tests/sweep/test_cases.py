"""[[cases]]: a sweep as a union of small factorials (an envelope), counted by hand."""

from __future__ import annotations

from pathlib import Path

import pytest

from confcheck import ConfigError
from orchestrator.cosim.sweep.spec import load_sweep_spec
from orchestrator.exo.sweep import plan_runs, sweep_spec_from_mapping

ROOT = Path(__file__).resolve().parents[2]

SPEC = {"grid": {"controller.type": ["pid", "tde-ipid"]},
        "cases": [{"name": "payload", "plant.parameters.payload_mass": [0.0, 10.0, 20.0]},
                  {"name": "push", "plant.parameters.payload_mass": [0.0, 20.0],
                   "disturbance.push_direction": [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
                   "disturbance.push_time": 4.82}]}


def test_cases_are_a_union_crossed_with_the_grid():
    """2 controllers x (3 + 2*2) case points = 14 runs; each case varies only its own
    paths (the others keep the base value) and names itself in the run's values."""
    spec = sweep_spec_from_mapping(SPEC)
    tasks = plan_runs(spec)
    assert spec.n_runs == len(tasks) == 14
    payload = [t for t in tasks if t.values_dict["case"] == "payload"]
    push = [t for t in tasks if t.values_dict["case"] == "push"]
    assert len(payload) == 6 and len(push) == 8
    assert all("disturbance" not in t.document for t in payload)
    assert {tuple(t.document["disturbance"]["push_direction"]) for t in push} == {
        (0.0, 1.0, 0.0), (1.0, 0.0, 0.0)}
    assert all(t.document["disturbance"]["push_time"] == 4.82 for t in push)
    assert "case" not in tasks[0].document  # a label, not a scenario key
    assert len({t.run_id for t in tasks}) == 14
    assert spec.varied[:3] == ("controller.type", "case", "plant.parameters.payload_mass")


@pytest.mark.parametrize("cases, key", [
    ([{"plant.parameters.payload_mass": [0.0]}], "cases[1].name"),
    ([{"name": "a", "x.y": [1]}, {"name": "a", "x.y": [2]}], "cases[2].name"),
    ([{"name": "a"}], "cases[1]"),
    ([{"name": "a", "case": ["b"]}], "cases[1].case"),
    ({"name": "a"}, "cases"),
])
def test_bad_cases_name_the_entry(cases, key):
    """A case without a name, a repeated name, an empty case, the reserved `case` key, or
    [cases] not being an array of tables: a ConfigError naming the entry."""
    with pytest.raises(ConfigError) as info:
        sweep_spec_from_mapping({"cases": cases})
    assert info.value.key == key


def test_a_path_in_grid_and_in_a_case_is_varied_twice():
    """A quantity may be varied in one place only."""
    with pytest.raises(ConfigError, match="varied twice"):
        sweep_spec_from_mapping({"grid": {"master.step": [0.001]},
                                 "cases": [{"name": "a", "master.step": [0.002]}]})


def test_the_shipped_envelope_has_the_issue_s_walks():
    """examples/envelope.toml: 3 controllers x 64 walks, per case as the envelope table
    lists them (payload 4, pushes 4 x 4 directions x 2 forces, 3 wearers x 2, 4 steps x 2,
    stairs up 3 x 2, down 2 x 2, friction 2 x 2)."""
    spec = load_sweep_spec(ROOT / "examples" / "envelope.toml")
    tasks = plan_runs(spec)
    per_case: dict[str, int] = {}
    for t in tasks:
        per_case[t.values_dict["case"]] = per_case.get(t.values_dict["case"], 0) + 1
    assert len(tasks) == 192
    assert {k: v // 3 for k, v in per_case.items()} == {
        "payload": 4, "push": 32, "wearer 50 kg 1.55 m": 2, "wearer 70 kg 1.75 m": 2,
        "wearer 100 kg 1.90 m": 2, "communication step": 8, "stairs up": 6,
        "stairs down": 4, "friction": 4}

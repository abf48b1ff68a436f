"""Fuzzed sweep specs: any TOML-like document is accepted or rejected with a one-line
ConfigError, never another exception."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from confcheck import ConfigError
from orchestrator.exo.sweep import plan_runs, sweep_spec_from_mapping

_scalar = st.one_of(st.booleans(), st.integers(-5, 5), st.floats(allow_nan=True),
                    st.text(max_size=6))
_value = st.recursive(_scalar, lambda c: st.one_of(st.lists(c, max_size=4),
                                                   st.dictionaries(st.text(max_size=6), c,
                                                                   max_size=3)),
                      max_leaves=8)
_path = st.one_of(st.text(max_size=8), st.sampled_from(
    ["plant.parameters.payload_mass", "controller.type", "gait.steps", "plant.parameters",
     "a..b", ".x", "x", "disturbance.push_force", "master.step"]))
_grid_value = st.one_of(_value, st.fixed_dictionaries(
    {"start": _scalar, "stop": _scalar, "num": st.integers(-2, 4)}))
_dist = st.one_of(_value, st.dictionaries(
    st.sampled_from(["uniform", "normal", "integers", "choice", "min", "max", "beta"]),
    st.one_of(st.lists(_scalar, max_size=3), _scalar), max_size=3))
_doc = st.fixed_dictionaries({}, optional={
    "set": st.dictionaries(_path, _value, max_size=3),
    "grid": st.one_of(st.dictionaries(_path, _grid_value, max_size=3), _scalar),
    "random": st.one_of(st.dictionaries(
        st.one_of(_path, st.sampled_from(["count", "seed"])),
        st.one_of(_dist, st.integers(-1, 3)), max_size=4), _scalar),
    "plot": st.dictionaries(st.sampled_from(["x", "group", "y"]), _scalar, max_size=2),
    "results": _scalar,
    "colour": _scalar,
})


@settings(max_examples=300, deadline=None, derandomize=True)
@given(_doc)
def test_any_spec_is_accepted_or_a_one_line_config_error(doc):
    """sweep_spec_from_mapping + plan_runs raise nothing but a one-line ConfigError."""
    try:
        spec = sweep_spec_from_mapping(doc)
        tasks = plan_runs(spec)
    except ConfigError as exc:
        assert "\n" not in str(exc)
        return
    assert len(tasks) == spec.n_runs >= 1

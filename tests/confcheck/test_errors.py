"""ConfigError keeps its location as fields: text, re-location and pickling."""

import pickle

from confcheck import ConfigError


def test_text_is_source_key_message_on_one_line():
    """str() is 'source: key: message', line breaks in any part escaped."""
    err = ConfigError("gait.T_d", "must be\n< T_c", source="walk.toml")
    assert str(err) == "walk.toml: gait.T_d: must be\\n< T_c"
    assert (err.source, err.key, err.message) == ("walk.toml", "gait.T_d", "must be\n< T_c")
    assert str(ConfigError("k", "m")) == "k: m"


def test_at_adds_a_source_once():
    """at(file) names the file; an error that already names one keeps it."""
    err = ConfigError("plant.base", "bad").at("a.toml")
    assert str(err) == "a.toml: plant.base: bad"
    assert err.at("b.toml") is err
    assert ConfigError("k", "m").at(None).source is None


def test_under_moves_the_key_and_keeps_the_rest():
    """under() swaps a key prefix (or prepends one) without touching message or source."""
    err = ConfigError("gait.T_d", "too long", source="s.toml")
    moved = err.under("reference.gait", replace="gait")
    assert (moved.key, moved.message, moved.source) == ("reference.gait.T_d", "too long",
                                                        "s.toml")
    assert err.under("x", replace="plant") is err
    assert ConfigError("T_d", "m").under("gait").key == "gait.T_d"


def test_pickle_round_trip_keeps_all_three_fields():
    """A ConfigError sent back from a Dask worker keeps source, key and message."""
    err = ConfigError("grid.plant.parameters.payload_mass", "must be >= 0",
                      source="/tmp/sweep.toml")
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is ConfigError
    assert (back.source, back.key, back.message, str(back)) == (
        err.source, err.key, err.message, str(err))


def test_config_error_has_one_import_path():
    """There is one ConfigError, imported from confcheck: the engine's errors module does
    not re-export it, and the controller's does not list it as its own."""
    import controller.errors
    import orchestrator.cosim.errors
    assert not hasattr(orchestrator.cosim.errors, "ConfigError")
    assert "ConfigError" not in controller.errors.__all__
    assert ConfigError.__module__ == "confcheck.errors"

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


def test_controller_and_engine_raise_the_same_class():
    """There is one ConfigError: the controller's and the engine's names are that class."""
    from controller.errors import ConfigError as C
    from orchestrator.cosim.errors import ConfigError as O
    assert C is ConfigError and O is ConfigError

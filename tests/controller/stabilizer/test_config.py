"""The [stabilizer] table: defaults, validation errors naming the key."""

from __future__ import annotations

import pytest

from confcheck import ConfigError
from controller.stabilizer.config import StabilizerConfig


def test_empty_table_gives_the_defaults():
    """An empty [stabilizer] table is the default configuration."""
    assert StabilizerConfig.from_mapping({}) == StabilizerConfig()


@pytest.mark.parametrize(("table", "key"), [
    ({"K9": 1.0}, "stabilizer.K9"),
    ({"T_ankle": 0.0}, "stabilizer.T_ankle"),
    ({"k_ankle": -1.0}, "stabilizer.k_ankle"),
    ({"K1": float("nan")}, "stabilizer.K1"),
    ({"K1": 10 ** 400}, "stabilizer.K1"),
    ({"enabled": 1}, "stabilizer.enabled"),
    ({"com_iterations": 1.5}, "stabilizer.com_iterations"),
    ({"bad\nkey": 1.0}, "stabilizer.bad\\nkey"),
])
def test_bad_values_raise_config_error_naming_the_key(table, key):
    """Unknown keys and out-of-range, non-finite or mistyped values raise ConfigError whose
    key names the entry, in one line."""
    with pytest.raises(ConfigError) as err:
        StabilizerConfig.from_mapping(table)
    assert err.value.key == key
    assert "\n" not in str(err.value)

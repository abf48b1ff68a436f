"""GaitConfig validation: bad values and unknown keys raise ConfigError naming the key."""

from __future__ import annotations

import pytest

from confcheck import ConfigError
from controller.gait import GaitConfig, default_config, load_gait_config, plan_gait


@pytest.mark.parametrize("mapping, key", [
    ({"T_d": 0.8}, "gait.T_d"),
    ({"T_d": 0.9}, "gait.T_d"),
    ({"D_s": -0.3}, "gait.D_s"),
    ({"steps": 2.5}, "gait.steps"),
    ({"terrain": "ice"}, "gait.terrain"),
    ({"T_o": 0.1}, "gait.T_o"),
    ({"dt": "1ms"}, "gait.dt"),
    ({"speed": 1.0}, "gait.speed"),
])
def test_bad_values_name_the_key(mapping, key):
    """Each bad or unknown entry raises ConfigError whose key is the dotted name."""
    with pytest.raises(ConfigError) as info:
        GaitConfig.from_mapping(mapping)
    assert info.value.key == key
    assert str(info.value).startswith(key + ":")


def test_where_prefix_is_used():
    """from_mapping(where=...) prefixes the key with the caller's table name."""
    with pytest.raises(ConfigError) as info:
        GaitConfig.from_mapping({"T_c": -1.0}, where="run.gait")
    assert info.value.key == "run.gait.T_c"


def test_H_below_ankle_height_is_rejected_by_the_planner():
    """A swing apex H not above the model's ankle height l_fh raises ConfigError gait.H."""
    with pytest.raises(ConfigError, match=r"^gait\.H: must be above the ankle height"):
        plan_gait(GaitConfig(H=0.05, steps=0))


def test_toml_round_trip(tmp_path):
    """A TOML [gait] table loads into the same config as from_mapping."""
    f = tmp_path / "g.toml"
    f.write_text("[gait]\nT_c = 0.9\nT_d = 0.18\nsteps = 3\nterrain = \"flat\"\n")
    assert load_gait_config(f) == GaitConfig(T_c=0.9, T_d=0.18, steps=3)
    f.write_text("[gait]\nT_x = 1\n")
    with pytest.raises(ConfigError, match="gait.T_x"):
        load_gait_config(f)


def test_default_configs_per_terrain():
    """default_config gives the dataclass defaults on flat ground and stair values on stairs."""
    assert default_config("flat") == GaitConfig()
    s = default_config("stairs", steps=2)
    assert s.terrain == "stairs" and s.steps == 2 and s.stair_count == 4
    assert s.stair_rise == pytest.approx(0.10)


def test_from_mapping_fills_terrain_defaults():
    """A mapping that only says terrain = "stairs" gets the stair defaults; given keys win."""
    assert GaitConfig.from_mapping({"terrain": "stairs"}) == default_config("stairs")
    c = GaitConfig.from_mapping({"terrain": "stairs", "T_c": 1.0})
    assert c.T_c == 1.0 and c.T_d == default_config("stairs").T_d
    assert GaitConfig.from_mapping({}) == GaitConfig()

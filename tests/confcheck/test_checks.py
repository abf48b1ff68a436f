"""The typed readers of confcheck.checks: the value back, or a ConfigError naming the key."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from confcheck import ConfigError, checks


def _error(fn, *args, **kwargs) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        fn(*args, **kwargs)
    assert "\n" not in str(info.value)
    return info.value


def test_number_returns_floats_and_names_the_key():
    """Ints, floats and numpy scalars come back as float; bools and strings are refused."""
    assert checks.number("a.b", 3) == 3.0 and type(checks.number("a.b", 3)) is float
    assert checks.number("a.b", np.float32(0.5)) == 0.5
    for bad in (True, "1", None, [1.0]):
        err = _error(checks.number, "a.b", bad)
        assert (err.key, err.message) == ("a.b", f"must be a number, got {bad!r}")


def test_number_bounds_and_finiteness():
    """lower/strict/upper bound the value; nan, inf and huge ints are not finite."""
    assert checks.number("k", 0.0, lower=0.0) == 0.0
    assert _error(checks.number, "k", 0.0, lower=0.0, strict=True).message == \
        "must be > 0, got 0.0"
    assert _error(checks.number, "k", -1, lower=0.0).message == "must be >= 0, got -1"
    assert _error(checks.number, "k", 2.0, lower=0.0, upper=1.0).message == \
        "must be >= 0 and <= 1, got 2.0"
    for bad in (math.nan, math.inf, -math.inf, 10 ** 400):
        assert _error(checks.number, "k", bad).message.startswith("must be finite")
    assert checks.number("k", math.inf, allow_inf=True) == math.inf
    assert _error(checks.number, "k", -math.inf, allow_inf=True).message.startswith(
        "must be finite")
    assert checks.number("k", None, allow_none=True) is None


def test_integer_refuses_floats_and_bools():
    """Whole numbers only, within lower..upper; the message states both bounds."""
    assert checks.integer("n", np.int64(4), lower=1) == 4
    for bad in (1.0, True, "2"):
        assert _error(checks.integer, "n", bad).message.startswith("must be a whole number")
    assert _error(checks.integer, "n", 0, lower=1, upper=9).message == \
        "must be a whole number >= 1 and <= 9, got 0"


def test_boolean_string_choice_table():
    """Each reader accepts exactly its type and says what it wanted."""
    assert checks.boolean("b", False) is False
    assert _error(checks.boolean, "b", 1).message == "must be true or false, got 1"
    assert checks.string("s", "x") == "x"
    assert _error(checks.string, "s", "  ").message == "must be a non-empty string, got '  '"
    assert checks.choice("c", "pid", ("pid", "lqr")) == "pid"
    assert _error(checks.choice, "c", ["pid"], ("pid",)).message == \
        "must be one of pid, got ['pid']"
    assert checks.table("t", {"a": 1}) == {"a": 1}
    assert _error(checks.table, "t", [1]).message == "must be a table, got list"


def test_lists_name_their_entries_from_one():
    """vector, string_list and joint_tuple name a bad entry key[i], i counted from 1."""
    assert checks.vector("d", [1, 0, 0], 3) == (1.0, 0.0, 0.0)
    assert _error(checks.vector, "d", [1, 0], 3).key == "d"
    assert _error(checks.vector, "d", [1, "x", 0], 3).key == "d[2]"
    assert checks.string_list("r", ["a"]) == ("a",)
    assert checks.string_list("r", None, allow_none=True) is None
    assert _error(checks.string_list, "r", ["a", 2]).key == "r[2]"
    assert _error(checks.string_list, "r", "a").key == "r"


def test_joint_tuple_checks_count_and_every_entry():
    """One number per joint: wrong count, empty, out of range or non-finite entries fail."""
    assert checks.joint_tuple("c.Kp", np.array([1, 2]), 2, lower=0.0) == (1.0, 2.0)
    assert checks.joint_tuple("c.tau", [math.inf], None, lower=0.0, strict=True,
                              allow_inf=True) == (math.inf,)
    assert _error(checks.joint_tuple, "c.Kp", [1.0], 2).message == \
        "must have 2 entries (one per joint), has 1"
    assert _error(checks.joint_tuple, "c.Kp", [], None).message == "needs at least one joint"
    assert _error(checks.joint_tuple, "c.Kp", [1.0, -1.0], 2, lower=0.0).key == "c.Kp[2]"
    assert _error(checks.joint_tuple, "c.Kp", 1.0, 1).key == "c.Kp"


def test_per_joint_broadcasts_a_scalar():
    """A scalar fills every joint; a list must have n entries; entries are only typed."""
    np.testing.assert_array_equal(checks.per_joint("k", 2, 3), [2.0, 2.0, 2.0])
    np.testing.assert_array_equal(checks.per_joint("k", [1, math.inf], 2), [1.0, math.inf])
    assert _error(checks.per_joint, "k", [1.0], 2).message == \
        "must be a scalar or have 2 entries (one per joint), has 1"
    assert _error(checks.per_joint, "k", [1.0, True], 2).key == "k[2]"
    assert _error(checks.per_joint, "k", "1", 2).key == "k"


def test_path_is_relative_to_base():
    """A relative path joins base, an absolute one does not; a bad ~user is an error."""
    assert checks.path("p", "a.fmu", Path("/x")) == Path("/x/a.fmu")
    assert checks.path("p", "/y/a.fmu", Path("/x")) == Path("/y/a.fmu")
    assert checks.path("p", "a.fmu") == Path("a.fmu")
    assert _error(checks.path, "p", "~no_such_user_here/a").key == "p"


def test_reject_unknown_names_the_first_unknown_key():
    """The first unknown entry in sorted order is named; escape=True escapes its name."""
    checks.reject_unknown("s", {"a": 1}, ("a", "b"))
    err = _error(checks.reject_unknown, "s", {"z": 1, "bad\nkey": 2, "a": 3}, ("a",))
    assert (err.key, err.message) == ("s.bad\nkey", "unknown key (known: a)")
    assert str(err) == "s.bad\\nkey: unknown key (known: a)"
    err = _error(checks.reject_unknown, "s", {"bad\nkey": 2}, ("a",), escape=True)
    assert err.key == "s.bad\\nkey"
    err = _error(checks.reject_unknown, "", {"x": 1}, ("b", "a"), what="section")
    assert (err.key, err.message) == ("x", "unknown section (known: a, b)")


def test_from_table_builds_a_dataclass():
    """from_table passes the table as keywords after refusing unknown entries."""
    @dataclasses.dataclass(frozen=True, kw_only=True)
    class Section:
        a: int = 1

    assert checks.from_table(Section, {"a": 2}, "sec") == Section(a=2)
    assert _error(checks.from_table, Section, {"b": 2}, "sec").key == "sec.b"
    assert _error(checks.from_table, Section, 3, "sec").key == "sec"


def test_long_values_are_shown_bounded():
    """A huge bad value is shown in at most 40 characters."""
    err = _error(checks.number, "k", "x" * 1000)
    assert len(err.message) < 80 and err.message.endswith("...")

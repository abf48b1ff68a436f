"""The large-output comparison helpers fail at once, in one line, naming the first difference."""

from __future__ import annotations

import time

import pytest

from tests.same_text import assert_same_text, assert_text_prefix


def _csv(n: int, changed: int | None = None) -> bytes:
    rows = [",".join(f"{(i * 7 + j) * 1e-3:.17g}" for j in range(150)) for i in range(n)]
    if changed is not None:
        rows[changed] = rows[changed].replace("1", "2", 1)
    return ("\n".join(rows) + "\n").encode()


def test_a_difference_in_megabytes_is_reported_fast_as_its_first_line():
    """Two 4 MB CSV texts that differ in one row: the failure names that row (1-based) in a
    message of one line, well under a second (a difflib diff of the same took minutes)."""
    a, b = _csv(2000), _csv(2000, changed=1234)
    assert len(a) > 3_000_000
    assert_same_text(a, a)
    t0 = time.perf_counter()
    with pytest.raises(AssertionError, match=r"^results differ: line 1235 differs") as info:
        assert_same_text(a, b, "results")
    assert time.perf_counter() - t0 < 1.0
    assert "\n" not in str(info.value) and len(str(info.value)) < 500


def test_prefix_accepts_a_true_prefix_and_names_the_first_wrong_line():
    """A run cut short matches the first lines of the full run; a changed line or extra
    lines do not."""
    full = ["h", "1", "2", "3"]
    assert_text_prefix(full[:3], full)
    assert_text_prefix("h\n1\n", "h\n1\n2\n")
    with pytest.raises(AssertionError, match="line 2 differs"):
        assert_text_prefix(["h", "x"], full)
    with pytest.raises(AssertionError, match="5 lines != 4 lines"):
        assert_text_prefix([*full, "4"], full)

"""The push-force bisection on cheap real functions (a threshold, a non-monotonic one)."""

from __future__ import annotations

import pytest

from orchestrator.exo.push.bisection import Bisection


def _run(b: Bisection, survives) -> int:
    n = 0
    while (f := b.next_force()) is not None:
        b.record(f, survives(f))
        n += 1
    return n


def test_finds_a_threshold_within_the_tolerance_in_log2_steps():
    """Survival below 373.2 N: with f_max 800 N and tol 50 N the result brackets 373.2 N
    to 50 N after 1 + ceil(log2(800/50)) = 5 walks, first trying 800, then 400, 200, 300,
    350 N."""
    b = Bisection(f_max=800.0, tol=50.0)
    assert _run(b, lambda f: f <= 373.2) == 5
    assert [f for f, _ in b.tries] == [800.0, 400.0, 200.0, 300.0, 350.0]
    assert b.lo == 350.0 and b.hi == 400.0 and not b.at_least
    assert b.lo <= 373.2 < b.hi and b.hi - b.lo <= 50.0


def test_surviving_the_largest_force_is_a_lower_bound():
    """A walk that survives f_max ends the search at once with at_least set."""
    b = Bisection(f_max=800.0, tol=50.0)
    assert _run(b, lambda f: True) == 1
    assert b.lo == 800.0 and b.hi is None and b.at_least and b.done


def test_falling_at_every_force_gives_zero():
    """A walk that falls at every tried force ends at lo = 0 with hi within tol of 0."""
    b = Bisection(f_max=800.0, tol=50.0)
    _run(b, lambda f: False)
    assert b.lo == 0.0 and b.hi == 50.0


def test_a_non_monotonic_survival_still_ends_on_one_boundary():
    """Survival in [0, 300] and [500, 600] only: the bracket closes on a survived force
    below a failed one 50 N above it (here the 300 N edge: 800 and 400 fail first)."""
    b = Bisection(f_max=800.0, tol=50.0)
    _run(b, lambda f: f <= 300.0 or 500.0 <= f <= 600.0)
    assert (b.lo, b.hi) == (300.0, 350.0)


@pytest.mark.parametrize(("f_max", "tol"), [(0.0, 1.0), (100.0, 0.0), (-1.0, 1.0)])
def test_bad_bounds_raise(f_max, tol):
    """f_max and tol must be positive."""
    with pytest.raises(ValueError, match="must be > 0"):
        Bisection(f_max=f_max, tol=tol)


def test_results_round_trip_through_the_json(tmp_path):
    """write_results then read_results gives back each cell's bracket and capacity."""
    from orchestrator.exo.push.capacity import (
        CellResult,
        PushSetup,
        cells_of,
        read_results,
        write_results,
    )

    setup = PushSetup(max_impulse=80.0, tolerance=5.0)
    results = []
    for cell, limit in zip(cells_of(["pid"], ["ideal"], [0.0], [False, True], ["left"]),
                           (373.2, 900.0)):
        r = CellResult(cell=cell, search=Bisection(f_max=800.0, tol=50.0))
        while (f := r.search.next_force()) is not None:
            r.search.record(f, f <= limit)
            r.walks.append({"force_N": f, "walk_success": f <= limit})
        results.append(r)
    write_results(results, setup, tmp_path)
    back, setup2 = read_results(tmp_path / "push_capacity.json")
    assert setup2 == setup
    assert [(b.search.lo, b.search.hi, b.search.at_least) for b in back] == \
        [(350.0, 400.0, False), (800.0, None, True)]
    assert "| pid | ideal | 0 | on | ≥ 80 |" in (tmp_path / "push_capacity.md").read_text()

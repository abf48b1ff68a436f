"""``exocosim view``: its output on good input, one line and exit 1 on bad input."""

from __future__ import annotations

import pytest

from tests.orchestrator.report.conftest import exocosim


def test_view_missing_directory_is_one_line(tmp_path):
    """A directory that does not exist: exit 1, one line naming it, no traceback."""
    r = exocosim("view", tmp_path / "nope", "--no-open")
    assert r.returncode == 1
    assert r.stderr.strip().splitlines() == [
        f"exocosim view: error: {tmp_path / 'nope'}: no such directory"]


def test_view_of_a_directory_without_results_is_one_line(tmp_path):
    """A directory that no run, compare or sweep wrote: exit 1, one line saying so."""
    (tmp_path / "notes.txt").write_text("x")
    r = exocosim("view", tmp_path, "--no-open")
    assert r.returncode == 1
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and "is not a results directory" in lines[0]
    assert "Traceback" not in r.stderr


@pytest.mark.slow
@pytest.mark.parametrize("results", ["walk_dir", "compare_dir"])
def test_view_rewrites_the_report_and_prints_its_path(results, request):
    """``view DIR --no-open`` on a run's or a comparison's directory writes DIR/report.html
    again and prints its path alone."""
    directory = request.getfixturevalue(results)
    report = directory / "report.html"
    report.unlink()
    r = exocosim("view", directory, "--no-open")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(report)
    assert report.stat().st_size > 0


def test_compare_report_does_not_apply_to_heldout(tmp_path):
    """``compare --heldout --report``: exit 1 and one line saying --report does not apply."""
    r = exocosim("compare", "--heldout", "--report", "--out", tmp_path)
    assert r.returncode == 1
    expected = ("exocosim compare: error: --report applies to a comparison on one scenario, "
                "not to --heldout")
    assert r.stderr.strip().splitlines() == [expected]

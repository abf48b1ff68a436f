"""Which page a directory gets, and which samples become frames (no browser, no walk)."""

from __future__ import annotations

import numpy as np
import pytest

from orchestrator.exo.report import ReportError, kind_of
from orchestrator.exo.report.walker import MAX_FPS, frame_indices


@pytest.mark.parametrize("files, kind", [(("results.csv", "summary.json"), "run"),
                                         (("results.parquet", "summary.json"), "run"),
                                         (("comparison.json",), "compare"),
                                         (("sweep.csv",), "sweep")])
def test_kind_is_read_from_the_files_a_command_writes(tmp_path, files, kind):
    """results + summary → run, comparison.json → compare, sweep.csv → sweep."""
    for name in files:
        (tmp_path / name).write_text("")
    assert kind_of(tmp_path) == kind


@pytest.mark.parametrize("files", [(), ("results.csv",), ("summary.json",)])
def test_a_directory_without_a_whole_result_is_refused(tmp_path, files):
    """Results without a summary (or the reverse) are no run: ReportError naming the dir."""
    for name in files:
        (tmp_path / name).write_text("")
    with pytest.raises(ReportError, match="is not a results directory") as info:
        kind_of(tmp_path)
    assert info.value.path == str(tmp_path)


def test_a_file_is_not_a_results_directory(tmp_path):
    """A path to a file: ReportError 'is not a directory'."""
    (tmp_path / "results.csv").write_text("")
    with pytest.raises(ReportError, match="is not a directory"):
        kind_of(tmp_path / "results.csv")


@pytest.mark.parametrize("dt, every", [(1e-3, 17), (5e-3, 4), (1.0 / 60, 1), (0.05, 1)])
def test_frames_are_at_most_60_per_second_of_simulated_time(dt, every):
    """Samples dt apart become every k-th sample, k = ceil(1/(60 dt)), plus the last."""
    t = np.arange(1001) * dt
    idx = frame_indices(t)
    assert idx[0] == 0 and idx[-1] == 1000
    assert np.all(np.diff(idx[:-1]) == every)
    assert np.all(np.diff(t[idx[:-1]]) >= 1.0 / MAX_FPS - 1e-9)

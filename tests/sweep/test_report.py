"""Aggregation of sweep rows: fall rate, error statistics and totals, computed by hand."""

from __future__ import annotations

import math

import pytest

from orchestrator.cosim.sweep.table import flatten_summary
from orchestrator.exo.sweep.report import aggregate, markdown_table


def _row(ctrl: str, m: float, rms: list[float], fallen: bool, peak: float) -> dict:
    return {"values": {"controller.type": ctrl, "plant.parameters.payload_mass": m},
            "status": "fallen" if fallen else "completed",
            "summary": {"rms_error_rad": rms, "max_error_rad": [2 * r for r in rms],
                        "peak_torque_Nm": [peak, peak / 2], "fallen": fallen,
                        "steps_completed": 2 if fallen else 4,
                        "fall_time_s": 1.5 if fallen else None}}


def test_aggregate_by_group_and_x_matches_hand_computation():
    """Fall rate = fallen/with-summary, mean/std of per-run mean RMS, max of max error; a
    crashed row counts as a run without summary."""
    rows = [_row("pid", 0.0, [0.01, 0.03], False, 10.0),
            _row("pid", 0.0, [0.05, 0.07], True, 30.0),
            {"values": {"controller.type": "pid", "plant.parameters.payload_mass": 0.0},
             "status": "crashed", "summary": {}},
            _row("pid", 10.0, [0.02, 0.02], False, 5.0)]
    stats = aggregate(rows, "plant.parameters.payload_mass", "controller.type")
    assert [(s.group, s.x) for s in stats] == [("pid", 0.0), ("pid", 10.0)]
    s0 = stats[0]
    assert (s0.n, s0.n_summary, s0.n_fallen) == (3, 2, 1)
    assert s0.fall_rate == 0.5
    assert s0.rms_error_mean == pytest.approx(0.04) and s0.rms_error_std == pytest.approx(0.02)
    assert s0.max_error == pytest.approx(0.14) and s0.peak_torque == 30.0
    assert s0.steps_mean == 3.0 and s0.fall_time_mean == 1.5
    assert math.isnan(stats[1].fall_time_mean)
    total = aggregate(rows, None, "controller.type")
    assert len(total) == 1 and total[0].n == 4 and total[0].fall_rate == pytest.approx(1 / 3)
    text = markdown_table(stats, "plant.parameters.payload_mass", "controller.type")
    assert f"| {math.degrees(0.04):.3f} |" in text and "| 0.50 |" in text


def test_flatten_summary_lists_are_one_based_and_status_is_left_out():
    """Lists over joints become key[1]..key[n]; tables key.sub; status is not a metric."""
    flat = flatten_summary({"status": "completed", "rms_error_rad": [0.1, 0.2],
                            "extra": {"a": 1}, "fallen": False})
    assert flat == {"rms_error_rad[1]": 0.1, "rms_error_rad[2]": 0.2, "extra.a": 1,
                    "fallen": False}


def test_success_rate_counts_only_runs_that_report_walk_success():
    """success rate = walk_success true / runs reporting it; shown next to the fall rate."""
    rows = [_row("pid", 0.0, [0.01], False, 1.0) for _ in range(4)]
    for r, ok in zip(rows, (True, True, False, None)):
        if ok is not None:
            r["summary"]["walk_success"] = ok
    (s,) = aggregate(rows, "plant.parameters.payload_mass", "controller.type")
    assert (s.n_success, s.success_rate) == (2, pytest.approx(2 / 3))
    text = markdown_table([s], "plant.parameters.payload_mass", "controller.type")
    assert "| fall rate | success rate |" in text and "| 0.00 | 0.67 |" in text


def test_a_spec_with_cases_gets_a_per_case_table_and_figure(tmp_path):
    """With [[cases]] the report adds one row per (controller, case) with its success rate,
    and sweep_cases.png."""
    from orchestrator.exo.sweep import sweep_spec_from_mapping
    from orchestrator.exo.sweep.report import write_sweep_report
    spec = sweep_spec_from_mapping({
        "grid": {"controller.type": ["pid", "tde-ipid"]},
        "cases": [{"name": "payload", "plant.parameters.payload_mass": [0.0, 10.0]},
                  {"name": "step", "master.step": [0.002]}]})
    rows = []
    for ctrl, case, ok in (("pid", "payload", True), ("pid", "payload", False),
                           ("pid", "step", False), ("tde-ipid", "payload", True),
                           ("tde-ipid", "payload", True), ("tde-ipid", "step", True)):
        r = _row(ctrl, 0.0, [0.01], not ok, 1.0)
        r["values"]["case"] = case
        r["summary"]["walk_success"] = ok
        rows.append(r)
    written = write_sweep_report(spec, rows, tmp_path)
    assert tmp_path / "sweep_cases.png" in written
    text = (tmp_path / "sweep_table.md").read_text()
    assert "| pid | payload | 2 | 2 | 1 | 0.50 | 0.50 |" in text
    assert "| tde-ipid | step | 1 | 1 | 0 | 0.00 | 1.00 |" in text


def test_clean_rate_counts_only_runs_that_report_clean_walk(tmp_path):
    """clean rate = clean_walk true / runs reporting it, beside the success rate in the
    table; the per-case figure is drawn with it."""
    from orchestrator.exo.sweep import sweep_spec_from_mapping
    from orchestrator.exo.sweep.report import write_sweep_report
    rows = [_row("pid", 0.0, [0.01], False, 1.0) for _ in range(4)]
    for r, ok, clean in zip(rows, (True, True, True, False), (True, False, None, False)):
        r["summary"]["walk_success"] = ok
        if clean is not None:
            r["summary"]["clean_walk"] = clean
        r["values"]["case"] = "payload"
    (s,) = aggregate(rows, "plant.parameters.payload_mass", "controller.type")
    assert (s.n_clean, s.clean_rate) == (1, pytest.approx(1 / 3))
    text = markdown_table([s], "plant.parameters.payload_mass", "controller.type")
    assert "| success rate | clean rate |" in text and "| 0.75 | 0.33 |" in text
    spec = sweep_spec_from_mapping({
        "grid": {"controller.type": ["pid"]},
        "cases": [{"name": "payload", "plant.parameters.payload_mass": [0.0]}]})
    assert tmp_path / "sweep_cases.png" in write_sweep_report(spec, rows, tmp_path)

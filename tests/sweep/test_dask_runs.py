"""Sweeps on a real 2-worker LocalCluster: equal to in-process runs, failures, crash, resume."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from orchestrator.cli import main
from orchestrator.exo.scenario import run_scenario, scenario_from_mapping
from orchestrator.exo.sweep import (
    load_sweep_spec,
    plan_runs,
    read_sweep_csv,
    run_sweep,
    validate_runs,
)

from .conftest import write_base

TIMING_KEYS = ("wall_time_s", "real_time_factor")


def _spec(directory: Path, body: str) -> Path:
    path = directory / "spec.toml"
    path.write_text('base = "base.toml"\n' + body)
    return path


def _cell(x: object) -> str:
    """How sweep.csv writes a metric (repr of floats, empty for null)."""
    if x is None:
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    return repr(x) if isinstance(x, float) else str(x)


def test_sweep_rows_equal_in_process_runs(sweep_fmu, tmp_path, client):
    """6 runs on 2 Dask workers give exactly the summaries of the same runs done in-process."""
    write_base(tmp_path, sweep_fmu)
    spec = load_sweep_spec(_spec(tmp_path, """
[grid]
"controller.type" = ["pid", "tde-ipidesmc"]
"plant.parameters.mgl" = { start = 1.0, stop = 3.0, num = 3 }
"""))
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    out = tmp_path / "out"
    outcome = run_sweep(client, tasks, out, spec.varied)
    assert len(outcome.rows) == 6 and outcome.count("completed") == 6
    csv_rows = {r["run_id"]: r for r in read_sweep_csv(out / "sweep.csv")}
    assert [r["run_id"] for r in read_sweep_csv(out / "sweep.csv")] == [t.run_id for t in tasks]
    for task in tasks:
        alone = run_scenario(scenario_from_mapping(task.document,
                                                   base_dir=Path(task.base_dir))).summary
        mine = json.loads((out / "runs" / task.run_id / "summary.json").read_text())
        for key, value in alone.items():
            if key in TIMING_KEYS:
                continue
            assert mine[key] == (None if isinstance(value, float) and not math.isfinite(value)
                                 else value), key
        row = csv_rows[task.run_id]
        assert row["controller.type"] == task.values_dict["controller.type"]
        assert float(row["plant.parameters.mgl"]) == task.values_dict["plant.parameters.mgl"]
        assert row["rms_error_rad[1]"] == _cell(alone["rms_error_rad"][0])
        assert row["peak_torque_Nm[1]"] == _cell(alone["peak_torque_Nm"][0])


def test_failures_are_recorded_a_killed_worker_is_retried_and_resume_keeps_them(
        sweep_fmu, tmp_path, client):
    """A raising run is 'failed' after one attempt (not retried); a run whose FMU ends its
    worker with os._exit (in the worker's process: isolate = false) is run again with its
    FMU isolated and completes with attempts = 2; the others complete. --resume keeps the
    failed runs (exit 1, nothing rerun); --resume --retry-failed runs exactly those again."""
    write_base(tmp_path, sweep_fmu)
    (tmp_path / "broken.csv").write_text("time,q[1]\n0.0,not-a-number\n")
    flag = tmp_path / "crash.flag"
    flag.write_text("crash once")
    spec = load_sweep_spec(_spec(tmp_path, f"""
[set]
"plant.parameters.crash_at" = 0.1
"plant.isolate" = false
[grid]
"plant.parameters.crash_flag" = ["{tmp_path / 'absent.flag'}", "{flag}"]
"reference.csv" = ["ref.csv", "broken.csv"]
"controller.type" = ["pid", "tde-ipid"]
"""))
    tasks = plan_runs(spec)
    out = tmp_path / "out"
    first = run_sweep(client, tasks, out, spec.varied)
    by_status: dict[str, list[str]] = {}
    for row in first.rows:
        by_status.setdefault(row["status"], []).append(row["run_id"])
    # (absent, ref) × 2 controllers complete; broken.csv × 4 fail; (flag, ref): one crashes
    # its worker once and completes on the retry, the other completes
    assert len(by_status["failed"]) == 4
    assert "crashed" not in by_status
    assert len(by_status["completed"]) == 4
    rows = {r["run_id"]: r for r in read_sweep_csv(out / "sweep.csv")}
    assert sorted(r["attempts"] for r in rows.values()) == ["1"] * 7 + ["2"]
    retried = next(rid for rid, r in rows.items() if r["attempts"] == "2")
    assert rows[retried]["plant.parameters.crash_flag"] == str(flag)
    assert float(rows[retried]["rms_error_rad[1]"]) > 0.0
    assert not flag.exists()
    for rid in by_status["failed"]:
        assert "broken.csv" in rows[rid]["reference.csv"] and rows[rid]["error"]
        assert rows[rid]["attempts"] == "1"
        assert not (out / "runs" / rid / "summary.json").exists()
    stamps = {rid: (out / "runs" / rid / "row.json").stat().st_mtime_ns for rid in rows}

    args = ["sweep", str(spec.source), "--out", str(out), "--resume", "--workers", "2",
            "--no-plots"]
    assert main(args) == 1  # the kept failed runs
    assert {rid: (out / "runs" / rid / "row.json").stat().st_mtime_ns
            for rid in rows} == stamps
    assert main([*args, "--retry-failed"]) == 1  # the broken.csv runs fail again
    rows = {r["run_id"]: r for r in read_sweep_csv(out / "sweep.csv")}
    assert sorted(r["status"] for r in rows.values()) == ["completed"] * 4 + ["failed"] * 4
    for rid, stamp in stamps.items():
        moved = (out / "runs" / rid / "row.json").stat().st_mtime_ns != stamp
        assert moved == (rid in by_status["failed"]), rid


def test_an_isolated_crash_costs_one_run_not_the_worker(sweep_fmu, tmp_path, client):
    """Isolated (the default for a foreign FMU), the run whose FMU calls os._exit at
    t = 0.1 s is a row with status 'error' naming the call and time, with its summary; the
    worker survives (same worker pids before and after) and the other run completes."""
    write_base(tmp_path, sweep_fmu)
    flag = tmp_path / "crash.flag"
    flag.write_text("crash once")
    spec = load_sweep_spec(_spec(tmp_path, f"""
[set]
"plant.parameters.crash_at" = 0.1
"plant.parameters.crash_flag" = "{flag}"
[grid]
"controller.type" = ["pid", "tde-ipid"]
"""))
    tasks = plan_runs(spec)
    pids = set(client.run(os.getpid).values())
    outcome = run_sweep(client, tasks, tmp_path / "out", spec.varied)
    statuses = sorted(r["status"] for r in outcome.rows)
    assert statuses == ["completed", "error"], outcome.rows
    bad = next(r for r in outcome.rows if r["status"] == "error")
    assert "plant: fmi2DoStep at t = 0.100000 s: the FMU's process exited with status 3" \
        in bad["error"]
    assert bad["summary"]["status"] == "error" and bad["summary"]["sim_time_s"] == 0.1
    assert set(client.run(os.getpid).values()) == pids


def test_a_row_reruns_alone_from_its_run_toml(sweep_fmu, tmp_path, client):
    """`exocosim run --config runs/<id>/run.toml` reproduces a Monte-Carlo row's metrics."""
    write_base(tmp_path, sweep_fmu)
    spec = load_sweep_spec(_spec(tmp_path, """
[set]
"disturbance.noise_q" = 1e-4
[random]
count = 2
seed = 5
"plant.parameters.b" = { uniform = [0.1, 1.0] }
"""))
    tasks = plan_runs(spec)
    out = tmp_path / "out"
    outcome = run_sweep(client, tasks, out, [p for p, _ in tasks[0].values])
    row = read_sweep_csv(out / "sweep.csv")[1]
    assert row["seed"] == "5" and row["draw"] == "1"
    alone = tmp_path / "alone"
    assert main(["run", "--config", str(out / "runs" / row["run_id"] / "run.toml"),
                 "--out", str(alone)]) == 0
    s = json.loads((alone / "summary.json").read_text())
    assert _cell(s["rms_error_rad"][0]) == row["rms_error_rad[1]"]
    assert outcome.rows[1]["values"]["plant.parameters.b"] == float(row["plant.parameters.b"])


def test_shipped_robustness_example_plans_and_its_runs_match_in_process(tmp_path, client):
    """examples/robustness.toml validates into 3×5×5 runs with common random numbers; three
    of its exoskeleton runs (30 kg payload, shortened to 0.3 s) give on Dask exactly the
    in-process numbers."""
    import dataclasses

    root = Path(__file__).resolve().parents[2]
    spec = load_sweep_spec(root / "examples" / "robustness.toml")
    tasks = plan_runs(spec)
    validate_runs(spec, tasks)
    assert len(tasks) == 75 and len({t.run_id for t in tasks}) == 75
    pushes = {t.values_dict["disturbance.push_force"] for t in tasks if t.draw == 0}
    assert len(pushes) == 1
    short = []
    for t in tasks:
        if t.draw == 0 and t.values_dict["plant.parameters.payload_mass"] == 30.0:
            doc = json.loads(json.dumps(t.document))
            doc["master"]["stop_time"] = 0.3
            short.append(dataclasses.replace(t, document=doc))
    assert [t.values_dict["controller.type"] for t in short] == ["pid", "tde-ipid",
                                                                 "tde-ipidesmc"]
    outcome = run_sweep(client, short, tmp_path / "out", spec.varied)
    assert [r["status"] for r in outcome.rows] == ["completed"] * 3
    for task, row in zip(short, outcome.rows):
        alone = run_scenario(scenario_from_mapping(task.document,
                                                   base_dir=Path(task.base_dir))).summary
        assert row["summary"]["rms_error_rad"] == alone["rms_error_rad"]
        assert row["summary"]["peak_torque_Nm"] == alone["peak_torque_Nm"]
        assert row["summary"]["controller"] == task.values_dict["controller.type"]


def test_cli_sweep_on_an_existing_scheduler(sweep_fmu, tmp_path, client, capsys):
    """`exocosim sweep --scheduler ADDRESS` runs on that cluster and writes csv and plot."""
    write_base(tmp_path, sweep_fmu)
    spec = _spec(tmp_path, """
[grid]
"controller.type" = ["pid", "tde-ipid"]
"plant.parameters.mgl" = [1.0, 2.0]
""")
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--scheduler", client.scheduler.address,
                 "--out", str(out)]) == 0
    assert "4 runs (4 run, 0 resumed): 4 with results" in capsys.readouterr().out
    rows = read_sweep_csv(out / "sweep.csv")
    assert [r["status"] for r in rows] == ["completed"] * 4
    assert (out / "sweep_plot.png").stat().st_size > 1000
    table = (out / "sweep_table.md").read_text()
    # 2 payload rows + 1 total row per controller
    assert table.count("| pid |") == 3 and table.count("| tde-ipid |") == 3
    assert table.count("| all |") == 2


def test_workers_keep_glibc_heap_trimming(client):
    """The embedded cluster's workers get Dask's one-thread BLAS settings but not its
    MALLOC_TRIM_THRESHOLD_ (which makes glibc map and page-fault every array above 128 KiB
    afresh)."""
    env = client.run(lambda: {k: os.environ.get(k) for k in
                              ("MALLOC_TRIM_THRESHOLD_", "OPENBLAS_NUM_THREADS")})
    assert len(env) == 2
    assert all(e == {"MALLOC_TRIM_THRESHOLD_": None, "OPENBLAS_NUM_THREADS": "1"}
               for e in env.values())

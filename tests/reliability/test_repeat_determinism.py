"""Repeated CLI processes on the real ExoPlant.fmu: every successful run exits 0 (pythonfmu's
destructor crash at exit stays fixed), and one configuration gives byte-identical
results.csv in separate processes, whatever the hash seed."""

from __future__ import annotations

import json

import pytest

from tests.same_text import assert_same_text

from .conftest import run_cli

N_RUNS = 30


@pytest.mark.slow
def test_thirty_consecutive_runs_exit_zero_with_identical_results(plant_fmu_path, tmp_path):
    """30 consecutive ``exocosim simulate ExoPlant.fmu`` processes (floating base, constant
    torques, 50 ms) each exit 0 with status completed and write the same results.csv."""
    first = None
    for i in range(N_RUNS):
        work = tmp_path / f"r{i:02d}"
        work.mkdir()
        run = run_cli(["simulate", str(plant_fmu_path), "--stop", "0.05", "--step", "0.001",
                       "--start", "tau[2]=5", "tau[7]=-5", "--record", "q[*]", "dq[*]",
                       "com[*]"], work, PYTHONHASHSEED=str(i))
        assert run.returncode == 0, f"run {i}: exit {run.returncode}: {run.stderr[-2000:]}"
        assert run.stderr == "" and run.summary["status"] == "completed"
        assert run.leftover_fmu_dirs() == []
        data = (run.out / "results.csv").read_bytes()
        first = first or data
        assert data == first, f"run {i} differs"
    assert first.count(b"\n") == 51 + 1  # header + 51 rows


SCENARIO = """
[plant]
fmu = "{fmu}"

[gait]
steps = 2

[master]
stop_time = 1.5

[disturbance]
push_force = 40.0
push_time = 0.5
push_duration = 0.1
noise_q = 1e-4
noise_ddq = 0.05
seed = 11

[output]
figures = false
"""


def test_same_configuration_is_byte_identical_across_processes(plant_fmu_path, tmp_path):
    """The floating-base walk with a push and seeded sensor noise, run in two processes
    with different PYTHONHASHSEED: byte-identical results.csv and equal summaries (apart
    from wall-clock fields)."""
    toml = tmp_path / "walk.toml"
    toml.write_text(SCENARIO.format(fmu=plant_fmu_path))
    runs = []
    for seed in ("0", "12345"):
        work = tmp_path / f"hash{seed}"
        work.mkdir()
        run = run_cli(["run", "--config", str(toml)], work, PYTHONHASHSEED=seed)
        assert run.returncode in (0, 1), run.stderr  # 1 = the walker fell (still a result)
        runs.append(run)
    a, b = ((r.out / "results.csv").read_bytes() for r in runs)
    assert_same_text(a, b, "results.csv of the two processes")
    assert a.count(b"\n") > 1000  # > 1 s of 1 ms rows

    def strip(s: dict) -> dict:
        return {k: v for k, v in s.items() if "wall" not in k and "real_time" not in k}
    sa, sb = (strip(json.loads((r.out / "summary.json").read_text())) for r in runs)
    assert sa == sb

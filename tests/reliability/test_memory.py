"""Long runs and memory, measured in fresh processes by :mod:`.memory_probe` (RSS from
``/proc/self/status``): RSS grows with simulated time only by the recorded rows, plant
FMU lifecycles in one process leave no plant behind, and isolated lifecycles leave the
master's memory flat."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .conftest import REPO, cli_env

MB = 2 ** 20
N_CYCLES = 100
N_ISOLATED = 40
WARM_UP = 10
LONG_STEPS = 145  # the planned walk then lasts 120.04 s (0.8 s per step + start/stop)


def _probe(tmp_path, *args: str) -> dict:
    r = subprocess.run([sys.executable, "-m", "tests.reliability.memory_probe", *args],
                       cwd=REPO, env=cli_env(tmp_path / "tmp"), capture_output=True,
                       text=True, timeout=900, check=False)
    assert r.returncode == 0, r.stderr[-3000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


@pytest.mark.slow
def test_120_s_run_grows_only_by_the_recorded_rows(plant_fmu_path, tmp_path):
    """A 120 s fixed-base run tracking the planned 145-step walk completes; from 10 s to the
    end RSS grows by the master's row buffer actually written (rows × 8 B × columns) and
    less than 8 MB more."""
    d = _probe(tmp_path, "long", str(plant_fmu_path), str(LONG_STEPS), str(tmp_path / "out"))
    assert d["status"] == "completed", d["reason"]
    assert d["sim_time_s"] >= 120.0 and d["rows"] == round(d["sim_time_s"] / 1e-3) + 1
    cps = d["checkpoints"]
    assert len(cps) == 12  # every 10 s of simulated time
    (_, k0, r0), (_, k1, r1) = cps[0], cps[-1]
    recorded = (k1 - k0) * d["row_bytes"]  # [bytes] rows written between the checkpoints
    excess = (r1 - r0) - recorded
    assert excess < 8 * MB, f"RSS grew {(r1 - r0) / MB:.1f} MB, rows {recorded / MB:.1f} MB"
    assert (tmp_path / "out" / "results.csv").stat().st_size > 100 * MB


@pytest.fixture(scope="module")
def cycles(plant_fmu_path, tmp_path_factory) -> dict:
    """RSS after each of 100 plant FMU lifecycles in one process."""
    return _probe(tmp_path_factory.mktemp("cycles"), "instances", str(plant_fmu_path),
                  str(N_CYCLES))


def test_fmu_lifecycles_free_every_plant(cycles):
    """After 100 lifecycles (extract, load, instantiate, 10 steps, terminate, free, unload) no
    slave instance nor ExoPlant is alive, no import path points into a deleted FMU, and RSS
    grows by < 0.3 MB per lifecycle."""
    assert cycles["alive"] == {"ExoPlantSlave": 0, "ExoPlant": 0}
    assert cycles["stale_sys_path"] == 0
    rss = cycles["rss"]
    per_cycle = (rss[-1] - rss[WARM_UP - 1]) / (N_CYCLES - WARM_UP)
    assert per_cycle < 0.3 * MB, f"{per_cycle / MB:.3f} MB per lifecycle"


def test_fmu_lifecycles_keep_one_slave_class(cycles):
    """However many in-process lifecycles ran, at most two ExoPlantSlave classes exist."""
    assert cycles["slave_classes"] <= 2


@pytest.fixture(scope="module")
def isolated_cycles(plant_fmu_path, tmp_path_factory) -> dict:
    """RSS of the master's process after each of 40 isolated plant FMU lifecycles."""
    return _probe(tmp_path_factory.mktemp("isolated"), "instances", str(plant_fmu_path),
                  str(N_ISOLATED), "isolate")


def test_isolated_fmu_lifecycles_leave_the_master_flat(isolated_cycles):
    """40 plant FMU lifecycles, each in its own child process (isolate = true): the
    master's RSS grows by less than 1 MB after warm-up (the in-process growth, which depends
    on what the process imported, stays in the children)."""
    rss = isolated_cycles["rss"]
    assert rss[-1] - rss[WARM_UP - 1] < 1 * MB, f"{(rss[-1] - rss[WARM_UP - 1]) / MB:.2f} MB"

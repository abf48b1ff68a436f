"""The plans and walking references reused across runs (:mod:`orchestrator.exo.scenario.memo`)
are bit for bit the ones the planner computes, from this process's store or from the disk
cache, and every caller gets its own copy."""

from __future__ import annotations

import dataclasses
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from controller.gait.planner import plan_gait
from controller.stabilizer.reference import walking_reference
from orchestrator.exo.scenario import load_scenario, memo
from plant_fmu.params import ExoParams


def arrays(obj: object) -> dict[str, bytes]:
    """The bytes of every array field of a plan or walking reference."""
    return {f.name: getattr(obj, f.name).tobytes() for f in dataclasses.fields(obj)
            if isinstance(getattr(obj, f.name), np.ndarray)}


@pytest.fixture()
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty disk cache of this test's own and an empty process store."""
    monkeypatch.setenv(memo.CACHE_ENV, str(tmp_path / "cache"))
    memo.clear()
    yield tmp_path / "cache" / "plans"
    memo.clear()


def gait(steps: int):
    return load_scenario(None, {"gait": {"steps": steps}}).gait


def test_reused_plan_and_reference_are_the_computed_ones(cache: Path) -> None:
    """A second call with equal arguments returns the direct computation's arrays exactly,
    in a new object; writing into one copy leaves the next untouched; so does the disk
    cache's copy in a process that has none stored (after clear)."""
    sc = load_scenario(None, {"gait": {"steps": 2}})
    params, cfg = ExoParams(), sc.extras["stabilizer"]
    plan = plan_gait(sc.gait, params)
    ref = walking_reference(plan, params, cfg)
    first = memo.plan_gait(sc.gait, params)
    first.q[:] = 0.0
    again = memo.plan_gait(sc.gait, params)
    assert again is not first and arrays(again) == arrays(plan) != arrays(first)
    first_ref = memo.walking_reference(again, params, cfg)
    first_ref.q[:] = 0.0
    assert arrays(memo.walking_reference(again, params, cfg)) == arrays(ref)
    assert len(list(cache.glob("*.pkl"))) == 2
    memo.clear()
    from_disk = memo.plan_gait(sc.gait, params)
    assert arrays(from_disk) == arrays(plan)
    assert arrays(memo.walking_reference(from_disk, params, cfg)) == arrays(ref)


def test_other_arguments_are_computed_anew(cache: Path) -> None:
    """Other gaits are planned, not taken from a stored one, also after more distinct
    arguments than the process store and the disk cache keep (the oldest files go)."""
    params = ExoParams()
    gaits = [gait(1 + n % 3) if n < 3 else dataclasses.replace(gait(1), T_c=0.8 + 0.01 * n)
             for n in range(memo.MAX_FILES + 2)]
    for g in gaits + gaits[:2]:
        assert arrays(memo.plan_gait(g, params)) == arrays(plan_gait(g, params))
    assert len(list(cache.glob("*.pkl"))) == memo.MAX_FILES
    assert not list(cache.glob(".part-*"))


def test_damaged_file_is_recomputed(cache: Path) -> None:
    """A cache file with a flipped byte or cut short is not used: the plan is computed again
    and the file rewritten whole."""
    params, g = ExoParams(), gait(1)
    plan = plan_gait(g, params)
    memo.plan_gait(g, params)
    (path,) = cache.glob("*.pkl")
    good = path.read_bytes()
    for bad in (good[:100] + bytes([good[100] ^ 1]) + good[101:], good[: len(good) // 2]):
        path.write_bytes(bad)
        memo.clear()
        assert arrays(memo.plan_gait(g, params)) == arrays(plan)
        assert path.read_bytes() == good


def test_cache_off_and_shared_directory_write_nothing(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    """EXOCOSIM_CACHE_DIR=off writes no file; a cache directory others can write is not
    used (loading a pickle runs code)."""
    params, g = ExoParams(), gait(1)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv(memo.CACHE_ENV, "off")
    memo.clear()
    assert memo.cache_dir() is None
    memo.plan_gait(g, params)
    assert list(tmp_path.rglob("*")) == []
    shared = tmp_path / "shared"
    (shared / "plans").mkdir(parents=True)
    os.chmod(shared / "plans", 0o777)
    monkeypatch.setenv(memo.CACHE_ENV, str(shared))
    memo.clear()
    assert arrays(memo.plan_gait(g, params)) == arrays(plan_gait(g, params))
    assert list((shared / "plans").iterdir()) == []
    memo.clear()


def test_a_run_with_a_cached_plan_imports_no_interpolation(cache: Path) -> None:
    """The second process running the default walk's first step takes the plan and the
    reference from the disk cache and imports neither scipy.interpolate nor scipy.spatial
    (scipy.linalg comes with numba's kernels)."""
    code = ("import sys\nfrom orchestrator.exo.scenario import load_scenario, run_scenario\n"
            f"run_scenario(load_scenario(None, {{'master': {{'stop_time': 0.002}}, "
            f"'output': {{'dir': {str(cache.parent / 'out')!r}}}}}))\n"
            "print(sorted(m for m in ('scipy.interpolate', 'scipy.spatial') "
            "if m in sys.modules), flush=True)\n"
            "import os; os._exit(0)  # as the CLI ends (orchestrator.cli.run says why)\n")
    env = {**os.environ, memo.CACHE_ENV: str(cache.parent)}
    outs = [subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                           text=True, check=True).stdout.strip().splitlines()[-1]
            for _ in range(2)]
    assert outs == ["['scipy.interpolate', 'scipy.spatial']", "[]"]


def test_equal_arguments_built_differently_share_a_key(cache: Path) -> None:
    """A gait config equal to another but made of other float objects (a pickle differs
    when objects are shared differently) finds the other's stored plan: one file."""
    params, g = ExoParams(), gait(2)
    fresh = {f.name: float.fromhex(getattr(g, f.name).hex()) for f in dataclasses.fields(g)
             if type(getattr(g, f.name)) is float}
    assert fresh
    twin = dataclasses.replace(g, **fresh)
    assert arrays(memo.plan_gait(g, params)) == arrays(memo.plan_gait(twin, params))
    memo.clear()
    memo.plan_gait(twin, params)
    assert len(list(cache.glob("*.pkl"))) == 1

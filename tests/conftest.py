"""Session fixtures shared by all test packages."""

import os
from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def plant_fmu_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ExoPlant.fmu`` built once per test session from the repo's sources (real pythonfmu
    build, post-processed modelDescription) into a temporary directory."""
    from plant_fmu.build import build_fmu

    return build_fmu(tmp_path_factory.mktemp("fmu"))


@pytest.fixture(scope="session", autouse=True)
def plan_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The session's own disk cache of plans (``EXOCOSIM_CACHE_DIR``, inherited by the
    commands the tests start), not the user's ``~/.cache/exocosim``."""
    d = tmp_path_factory.mktemp("exocosim_cache")
    os.environ["EXOCOSIM_CACHE_DIR"] = str(d)
    return d


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels() -> None:
    """The controller's numba kernels compiled (or loaded from numba's cache) before any
    test runs: a cold first call takes a minute or more, far beyond what timing-based tests
    (a signal sent 1.5 s into a run in a subprocess) allow."""
    from controller._warmup import warm_up

    warm_up()


@pytest.fixture(scope="session")
def controller_fmu_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ExoController.fmu`` built once per session from the repo's sources."""
    from controller_fmu.build import build_fmu

    return build_fmu(tmp_path_factory.mktemp("ctrl_fmu"))


@pytest.fixture(scope="session")
def plant3_fmu_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ExoPlant3.fmu`` (FMI 3.0, pythonfmu3) built once per session from the repo's
    sources."""
    from plant_fmu.build3 import build_fmu

    return build_fmu(tmp_path_factory.mktemp("fmu3"))


@pytest.fixture(scope="session")
def controller3_fmu_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ExoController3.fmu`` (FMI 3.0, pythonfmu3) built once per session."""
    from controller_fmu.build3 import build_fmu

    return build_fmu(tmp_path_factory.mktemp("ctrl_fmu3"))

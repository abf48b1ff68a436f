"""Fixtures of the controller-FMU tests."""

from pathlib import Path

import pytest


@pytest.fixture(scope="session")
def controller_fmu_path(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ExoController.fmu`` built once per session from the repo's sources."""
    from controller_fmu.build import build_fmu

    return build_fmu(tmp_path_factory.mktemp("ctrl_fmu"))

"""Fixtures of the orchestrator tests: small pythonfmu FMUs built from ``fmus/*.py``."""

from __future__ import annotations

from pathlib import Path

import pytest
from pythonfmu.builder import FmuBuilder

FMU_SCRIPTS = Path(__file__).parent / "fmus"


@pytest.fixture(scope="session")
def test_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Build every slave script under ``fmus/`` into a session temp dir; name → .fmu path."""
    dest = tmp_path_factory.mktemp("test_fmus")
    built = {}
    for script in sorted(FMU_SCRIPTS.glob("*.py")):
        built[script.stem] = Path(FmuBuilder.build_FMU(script, dest=dest))
    return built

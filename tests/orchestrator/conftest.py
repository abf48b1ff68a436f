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


@pytest.fixture(scope="session")
def exo_fmu(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The exoskeleton FMU: the plant's session fixture if present, else built here."""
    try:
        return Path(request.getfixturevalue("plant_fmu_path"))
    except pytest.FixtureLookupError:
        from plant_fmu.build import build_fmu
        return Path(build_fmu(tmp_path_factory.mktemp("exo_fmu")))


def write_two_joint_scenario(directory: Path, fmu: Path, *, extra: str = "",
                             master: str = "step = 0.001") -> Path:
    """A scenario for the foreign 2-joint FMU with an analytic reference CSV (positions only).

    q1 = 0.3·sin(π t), q2 = 0.2·(1 − cos(π t)) [rad], sampled every 10 ms over 2 s.
    """
    import numpy as np
    t = np.arange(201) * 0.01
    lines = ["time,q[1],q[2]"] + [f"{a!r},{b!r},{c!r}" for a, b, c in zip(
        t.tolist(), (0.3 * np.sin(np.pi * t)).tolist(),
        (0.2 * (1.0 - np.cos(np.pi * t))).tolist())]
    (directory / "ref.csv").write_text("\n".join(lines) + "\n")
    toml = directory / "two.toml"
    toml.write_text(f"""
[plant]
fmu = "{fmu}"
n_joints = 2
{extra}
[reference]
csv = "ref.csv"

[controller]
type = "tde-ipidesmc"
alpha = [1.0, 0.6667]   # 1/I of the test plant [rad/(s^2 N m)]

[master]
{master}

[output]
figures = false
""")
    return toml

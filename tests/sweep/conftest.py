"""Fixtures of the sweep tests: the SweepJoint FMU, a base scenario on it, a 2-worker
``LocalCluster`` shared by the module's tests."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pythonfmu.builder import FmuBuilder

FMU_SCRIPT = Path(__file__).parent / "fmus" / "SweepJoint.py"


@pytest.fixture(scope="session")
def sweep_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The one-pendulum test FMU that can fail or crash its process, built once."""
    return Path(FmuBuilder.build_FMU(FMU_SCRIPT, dest=tmp_path_factory.mktemp("sweep_fmu")))


def write_base(directory: Path, fmu: Path, *, stop_time: float = 0.3) -> Path:
    """``base.toml``: SweepJoint tracking q = 0.3·sin(π t) [rad] from ``ref.csv``, h = 1 ms."""
    t = np.arange(101) * 0.01
    (directory / "ref.csv").write_text("time,q[1]\n" + "\n".join(
        f"{a!r},{b!r}" for a, b in zip(t.tolist(), (0.3 * np.sin(np.pi * t)).tolist()))
        + "\n")
    base = directory / "base.toml"
    base.write_text(f"""
[plant]
fmu = "{fmu}"
n_joints = 1

[reference]
csv = "ref.csv"

[controller]
type = "tde-ipidesmc"
alpha = [1.0]

[master]
step = 0.001
stop_time = {stop_time!r}
""")
    return base


@pytest.fixture(scope="module")
def client() -> Iterator[Any]:
    """A real ``LocalCluster`` with 2 worker processes (1 thread each), as the CLI makes."""
    from orchestrator.exo.sweep import dask_client
    with dask_client(workers=2) as c:
        yield c

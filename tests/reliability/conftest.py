"""Fixtures of the reliability tests: the faulty test FMU and a CLI runner in a subprocess.

Every CLI run gets a private ``TMPDIR``: :class:`orchestrator.fmu_component.FMUComponent`
extracts each FMU into ``$TMPDIR/exocosim-fmu-*`` and removes it in ``free()``, so an empty
private ``TMPDIR`` after the run shows that every FMU was freed.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from pythonfmu.builder import FmuBuilder

from orchestrator.recording import read_csv

FMU_SCRIPTS = Path(__file__).parent / "fmus"
REPO = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def faulty_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``Faulty.fmu`` (``fmus/Faulty.py``) built once per session with pythonfmu."""
    dest = tmp_path_factory.mktemp("faulty_fmu")
    return Path(FmuBuilder.build_FMU(FMU_SCRIPTS / "Faulty.py", dest=dest))


@dataclass
class CliRun:
    """A finished ``python -m orchestrator.cli`` process and where it wrote."""

    returncode: int
    stdout: str
    stderr: str
    out: Path
    private_tmp: Path

    @property
    def summary(self) -> dict:
        return json.loads((self.out / "summary.json").read_text())

    @property
    def records(self) -> np.ndarray:
        return read_csv(self.out / "results.csv")

    def leftover_fmu_dirs(self) -> list[Path]:
        """FMU extraction directories not removed by ``free()``."""
        return sorted(self.private_tmp.glob("exocosim-fmu-*"))


def cli_env(private_tmp: Path, **extra: str) -> dict[str, str]:
    """Environment of a CLI subprocess: private TMPDIR, repo on the path."""
    private_tmp.mkdir(parents=True, exist_ok=True)
    return {**os.environ, "TMPDIR": str(private_tmp), **extra}


def run_cli(args: list[str], work: Path, *, timeout: float = 300.0, **env: str) -> CliRun:
    """Run ``python -m orchestrator.cli ARGS --out work/out`` in ``work`` and wait."""
    out = work / "out"
    tmp = work / "tmp"
    proc = subprocess.run([sys.executable, "-m", "orchestrator.cli", *args, "--out", str(out)],
                          cwd=work, env=cli_env(tmp, **env), capture_output=True, text=True,
                          timeout=timeout)
    return CliRun(proc.returncode, proc.stdout, proc.stderr, out, tmp)


def assert_one_line_failure(run: CliRun, status: int = 1) -> str:
    """Exit status ``status``, exactly one stderr line, no traceback; returns that line."""
    err = run.stderr.strip()
    assert run.returncode == status, run.stderr[-3000:]
    assert "Traceback" not in err, err
    assert len(err.splitlines()) == 1, err
    assert run.leftover_fmu_dirs() == [], "an FMU was not freed"
    return err

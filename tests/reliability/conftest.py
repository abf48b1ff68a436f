"""Fixtures of the reliability tests: the faulty test FMU and a CLI runner in a subprocess.

Every CLI run gets a private ``TMPDIR``: :class:`orchestrator.cosim.fmu_component.FMUComponent`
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

from orchestrator.cosim.recording import read_csv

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
                          timeout=timeout, check=False)
    return CliRun(proc.returncode, proc.stdout, proc.stderr, out, tmp)


def assert_one_line_failure(run: CliRun, status: int = 1) -> str:
    """Exit status ``status``, exactly one stderr line, no traceback; returns that line."""
    err = run.stderr.strip()
    assert run.returncode == status, run.stderr[-3000:]
    assert "Traceback" not in err, err
    assert len(err.splitlines()) == 1, err
    assert run.leftover_fmu_dirs() == [], "an FMU was not freed"
    return err


_ERROR_AT_XML = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ErrorAt"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}" variableNamingConvention="structured"
  numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ErrorAt" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="tau[1]" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="1" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="q[1]" valueReference="2" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="3" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="dq[1]" valueReference="4" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="dq[2]" valueReference="5" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="ddq[1]" valueReference="6" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="ddq[2]" valueReference="7" causality="output" variability="continuous"><Real/></ScalarVariable>
    <ScalarVariable name="error_at" valueReference="8" causality="parameter" variability="fixed" initial="exact"><Real start="-1"/></ScalarVariable>
    <ScalarVariable name="marker" valueReference="0" causality="parameter" variability="fixed" initial="exact"><String start=""/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/><Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/><Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/><Unknown index="8" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies=""/><Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/><Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/><Unknown index="8" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


@pytest.fixture(scope="session")
def error_at_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``ErrorAt.fmu``: ``fmus/error_at.c`` compiled with the system C compiler (a pythonfmu
    slave cannot return fmi2Error); skipped only when no C compiler is installed."""
    import shutil
    import sysconfig
    import zipfile

    import fmpy

    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler: the fmi2Error FMU cannot be built")
    if not sysconfig.get_platform().startswith("linux-x86_64"):
        pytest.skip("the fmi2Error FMU is built for linux64 only")
    dest = tmp_path_factory.mktemp("error_at_fmu")
    so = dest / "ErrorAt.so"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run([cc, "-shared", "-fPIC", "-O1", "-I", str(headers), "-o", str(so),
                    str(FMU_SCRIPTS / "error_at.c")], check=True, capture_output=True)
    fmu = dest / "ErrorAt.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", _ERROR_AT_XML)
        z.write(so, "binaries/linux64/ErrorAt.so")
    return fmu


_CRASH_AT_PARAMETERS = ("segfault_at", "exit_at", "hang_at", "alloc_at")


def _crash_at_xml() -> str:
    """``_ERROR_AT_XML`` renamed, with one Real parameter per fault (value references 8-11)."""
    xml = _ERROR_AT_XML.replace('modelName="ErrorAt"', 'modelName="CrashAt"').replace(
        'modelIdentifier="ErrorAt"', 'modelIdentifier="CrashAt"').replace(
        "{8c4e810f-3df3-4a00-8276-176fa3c9f000}", "{8c4e810f-3df3-4a00-8276-176fa3c9f001}")
    old = ('    <ScalarVariable name="error_at" valueReference="8" causality="parameter" '
           'variability="fixed" initial="exact"><Real start="-1"/></ScalarVariable>\n')
    assert old in xml
    new = "".join(f'    <ScalarVariable name="{n}" valueReference="{8 + i}" '
                  'causality="parameter" variability="fixed" initial="exact">'
                  '<Real start="-1"/></ScalarVariable>\n'
                  for i, n in enumerate(_CRASH_AT_PARAMETERS))
    return xml.replace(old, new)


@pytest.fixture(scope="session")
def crash_at_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """``CrashAt.fmu``: ``fmus/crash_at.c`` (segfault, ``_exit``, endless loop, unbounded
    allocation in fmi2DoStep) compiled with gcc for this session."""
    return _build_c_fmu(tmp_path_factory.mktemp("crash_at_fmu"), "crash_at.c", "CrashAt",
                        _crash_at_xml())


def _build_c_fmu(dest: Path, source: str, identifier: str, xml: str) -> Path:
    import shutil
    import zipfile

    import fmpy

    cc = shutil.which("gcc") or shutil.which("cc")
    assert cc is not None, "gcc is required to build the C test FMUs"
    so = dest / f"{identifier}.so"
    headers = Path(fmpy.__file__).parent / "c-code"  # fmpy ships the FMI 2.0 headers
    subprocess.run([cc, "-shared", "-fPIC", "-O1", "-I", str(headers), "-o", str(so),
                    str(FMU_SCRIPTS / source)], check=True, capture_output=True)
    fmu = dest / f"{identifier}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", xml)
        z.write(so, f"binaries/linux64/{identifier}.so")
    return fmu

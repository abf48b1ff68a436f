"""The Modelica Reference FMUs, FMI 3.0 build, under our master agree with fmpy.

The FMUs are built in the test session from the modelica/Reference-FMUs sources, the way
their CMakeLists.txt builds them with ``-DFMI_VERSION=3`` (one shared library per model from
``<Model>/model.c``, ``src/fmi3Functions.c`` and ``src/cosimulation.c`` with
``FMI_VERSION=3 DISABLE_PREFIX``; ``<Model>/FMI3.xml`` as the model description), with gcc
directly: no CMake is needed on a CI machine. Nothing of theirs is in this repository. PyPI
carries neither their sources nor built FMUs (checked: fmpy's wheel has no FMU, its example
downloads them at run time; fmu-manipulation-toolbox ships only the FMI headers), so the
sources come from ``REFERENCE_FMUS_DIR`` (a checkout or a bare git mirror of the repository);
without it the test is skipped with that reason (docs/fmi3.md gives the result measured in
the session that wrote it).
"""

from __future__ import annotations

import io
import os
import shutil
import subprocess
import tarfile
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from orchestrator.cosim.single_fmu import simulate_single_fmu

SOURCES_VAR = "REFERENCE_FMUS_DIR"
MODELS = ("BouncingBall", "Dahlquist", "Feedthrough", "Resource", "Stair", "VanDerPol",
          "StateSpace")
"""The Co-Simulation models of the FMI 3 build."""
STOP = {"BouncingBall": 3.0, "Dahlquist": 10.0, "Feedthrough": 2.0, "Resource": 1.0,
        "Stair": 10.0, "VanDerPol": 20.0, "StateSpace": 10.0}
"""[s] stop time of each comparison (the models' default experiments)."""
STEP = {"Feedthrough": 0.01, "Resource": 0.1, "StateSpace": 0.1}
"""[s] communication step where the default experiment has none."""


def _sources(dest: Path) -> Path:
    """The Reference-FMUs sources (``src``, ``include`` and the models) copied into ``dest``."""
    root = os.environ.get(SOURCES_VAR)
    if not root:
        pytest.skip(f"no Reference-FMUs sources: set {SOURCES_VAR} to a checkout or git "
                    "mirror of modelica/Reference-FMUs (PyPI carries neither their sources "
                    "nor built FMUs)")
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        pytest.skip("no C compiler: the Reference FMUs cannot be built from source")
    src = Path(root)
    paths = ["src", "include", *MODELS]
    if (src / "src").is_dir():
        for p in paths:
            shutil.copytree(src / p, dest / p)
    else:  # a bare git mirror
        tar = subprocess.run(["git", "--git-dir", str(src), "archive", "HEAD", *paths],
                             check=True, capture_output=True).stdout
        with tarfile.open(fileobj=io.BytesIO(tar)) as t:
            t.extractall(dest, filter="data")
    return dest


@pytest.fixture(scope="module")
def reference_fmus(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Every model of :data:`MODELS` built as an FMI 3.0 FMU for this platform."""
    work = _sources(tmp_path_factory.mktemp("reference_fmus_src"))
    cc = shutil.which("gcc") or shutil.which("cc")
    out = {}
    for model in MODELS:
        so = work / f"{model}.so"
        subprocess.run([cc, "-shared", "-fPIC", "-O1", "-DFMI_VERSION=3", "-DDISABLE_PREFIX",
                        "-I", str(work / "include"), "-I", str(work / model), "-o", str(so),
                        str(work / model / "model.c"), str(work / "src" / "fmi3Functions.c"),
                        str(work / "src" / "cosimulation.c"), "-lm"],
                       check=True, capture_output=True)
        fmu = work / f"{model}.fmu"
        with zipfile.ZipFile(fmu, "w") as z:
            z.write(work / model / "FMI3.xml", "modelDescription.xml")
            z.write(so, f"binaries/{fmpy.platform_tuple}/{model}.so")
            for extra in (work / model).glob("*.txt"):
                z.write(extra, f"resources/{extra.name}")
        out[model] = fmu
    return out


@pytest.mark.parametrize("model", MODELS)
def test_reference_fmu3_matches_fmpy(reference_fmus, model):
    """Every numeric output of the FMI 3 Reference FMU under our master (fixed step = the
    default experiment's) equals fmpy.simulate_fmu's on the same grid, bit for bit (Stair
    asks to terminate at t = 8.8 s under both)."""
    fmu = reference_fmus[model]
    md = fmpy.read_model_description(str(fmu))
    h = STEP.get(model) or float(md.defaultExperiment.stepSize)
    ours = simulate_single_fmu(fmu, stop_time=STOP[model], step=h)
    if model == "Stair":  # it asks to terminate when its counter reaches 10
        assert ours.status == "discarded" and "asked to terminate" in ours.reason
    else:
        assert ours.status == "completed", ours.reason
    theirs = fmpy.simulate_fmu(str(fmu), stop_time=STOP[model], step_size=h,
                               output_interval=h, fmi_type="CoSimulation")
    rec = ours.records
    n = min(len(rec), len(theirs))
    assert n >= round(STOP[model] / h) or model == "Stair", (len(rec), len(theirs))
    np.testing.assert_array_equal(rec["time"][:n], theirs["time"][:n])
    compared = 0
    for name in theirs.dtype.names[1:]:
        col = theirs[name]
        flat = col.reshape(len(col), -1)
        for k in range(flat.shape[1]):
            ours_name = f"fmu.{name}" if flat.shape[1] == 1 and col.ndim == 1 \
                else f"fmu.{name}[{k + 1}]"
            if ours_name in (rec.dtype.names or ()):
                np.testing.assert_array_equal(rec[ours_name][:n].astype(float),
                                              flat[:n, k].astype(float),
                                              err_msg=f"{model}.{name}")
                compared += 1
    assert compared >= 1

"""Native hosts: a minimal C program (gcc, fmpy's FMI headers) dlopens ExoPlant.fmu's and
ExoPlant3.fmu's binaries in a fresh process with only the environment ``exocosim fmu-env``
prints, runs 1 s through the FMI 2 / FMI 3 C API and matches fmpy-loaded runs exactly."""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import fmpy
import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.native_env import export_lines, native_host_env
from plant_fmu.fmu_variables import TABLE

HERE = Path(__file__).parent
STOP, STEP, TAU1, PAYLOAD = 1.0, 1e-3, 2.0, 5.0
N_REAL_OUT = len(TABLE.select(type="Real", causality="output"))


@pytest.fixture(scope="module")
def hosts(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    """``fmi2_host.c`` and ``fmi3_host.c`` compiled with gcc against fmpy's headers."""
    cc = shutil.which("gcc") or shutil.which("cc")
    assert cc is not None, "gcc is required to build the native test hosts"
    dest = tmp_path_factory.mktemp("hosts")
    headers = Path(fmpy.__file__).parent / "c-code"
    out = {}
    for version in (2, 3):
        exe = dest / f"fmi{version}_host"
        subprocess.run([cc, "-O1", "-Wall", "-I", str(headers), "-o", str(exe),
                        str(HERE / f"fmi{version}_host.c"), "-ldl"], check=True,
                       capture_output=True)
        out[version] = exe
    return out


def _fresh_env() -> dict[str, str]:
    """Nothing of this process's environment but PATH, plus the native host variables."""
    return {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), **native_host_env()}


def _unzip(fmu: Path, dest: Path) -> Path:
    with zipfile.ZipFile(fmu) as z:
        z.extractall(dest)
    return dest


def _reference(fmu: Path) -> np.ndarray:
    """(1001, 1 + 62): time and the real outputs of the same run loaded by fmpy here."""
    real_out = [v.name for v in TABLE if v.type == "Real" and v.causality == "output"]
    rows = []
    with FMUComponent("ref", fmu) as c:
        c.bind(["tau[1]"], real_out)
        c.setup(0.0, STOP)
        c.set_start({"payload_mass": PAYLOAD})
        c.initialize()
        n = round(STOP / STEP)
        for k in range(n + 1):
            c.read_outputs()
            rows.append([k * STEP, *c.y])
            if k == n:
                break
            c.u[0] = TAU1
            c.write_inputs()
            c.do_step(k * STEP, STEP)
    return np.array(rows)


def _parse(stdout: str) -> np.ndarray:
    return np.array([[float(x) for x in line.split(",")] for line in stdout.splitlines()])


def test_fmu_env_prints_three_exports(capsys: pytest.CaptureFixture[str]) -> None:
    """``exocosim fmu-env`` prints exactly the export lines of native_host_env(): an existing
    libpython, this Python's prefix and its site-packages."""
    assert main(["fmu-env"]) == 0
    out = capsys.readouterr().out.splitlines()
    env = native_host_env()
    assert out == export_lines(env) and len(out) == 3
    assert Path(env["LD_PRELOAD"]).is_file() and "libpython3" in env["LD_PRELOAD"]
    assert Path(env["PYTHONHOME"], "lib").is_dir()
    assert any(Path(p, "numpy").is_dir() for p in env["PYTHONPATH"].split(os.pathsep))


def test_fmi2_c_host_matches_fmpy(hosts, plant_fmu_path, tmp_path) -> None:
    """1 s of ExoPlant.fmu (tau[1] = 2 N·m, payload 5 kg) through the FMI 2 C API in a fresh
    process equals the same run loaded by fmpy, bit for bit."""
    root = _unzip(plant_fmu_path, tmp_path / "fmu")
    md = fmpy.read_model_description(str(root))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    so = root / "binaries" / "linux64" / "ExoPlant.so"
    args = [str(hosts[2]), str(so), (root / "resources").as_uri(), md.guid, str(STOP),
            str(STEP), "0", str(N_REAL_OUT), str(vr["tau[1]"]), str(TAU1),
            str(vr["payload_mass"]), str(PAYLOAD)]
    proc = subprocess.run(args, env=_fresh_env(), capture_output=True, text=True, check=False,
                          timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    np.testing.assert_array_equal(_parse(proc.stdout), _reference(plant_fmu_path))


def test_fmi2_c_host_needs_ld_preload(hosts, plant_fmu_path, tmp_path) -> None:
    """Without LD_PRELOAD the binary does not load in a C host (no DT_NEEDED on libpython):
    the variable is necessary, not folklore."""
    root = _unzip(plant_fmu_path, tmp_path / "fmu")
    env = _fresh_env()
    del env["LD_PRELOAD"]
    so = root / "binaries" / "linux64" / "ExoPlant.so"
    proc = subprocess.run([str(hosts[2]), str(so), (root / "resources").as_uri(), "x", "0.01",
                           "0.001", "0", "1", "0", "0", "0", "0"], env=env, check=False,
                          capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2 and "undefined symbol: _Py" in proc.stderr


def test_fmi3_c_host_matches_fmpy(hosts, plant3_fmu_path, tmp_path) -> None:
    """1 s of ExoPlant3.fmu through the FMI 3 C API (array get/set with nValues) in a fresh
    process equals the same run loaded by fmpy, bit for bit."""
    root = _unzip(plant3_fmu_path, tmp_path / "fmu")
    md = fmpy.read_model_description(str(root))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [v for v in md.modelVariables if v.causality == "output" and v.type == "Float64"]
    assert [v.valueReference for v in outs] == list(range(1, len(outs) + 1))
    so = root / "binaries" / "x86_64-linux" / "ExoPlant3.so"
    tau = ",".join(str(TAU1 if j == 0 else 0.0) for j in range(10))
    args = [str(hosts[3]), str(so), str(root / "resources") + "/", md.guid, str(STOP),
            str(STEP), "1", str(len(outs)), str(N_REAL_OUT), str(vr["tau"]), tau,
            str(vr["payload_mass"]), str(PAYLOAD)]
    proc = subprocess.run(args, env=_fresh_env(), capture_output=True, text=True, check=False,
                          timeout=300, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    np.testing.assert_array_equal(_parse(proc.stdout), _reference(plant3_fmu_path))

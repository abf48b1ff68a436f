"""The one builder: both FMUs carry the kit and a source stamp; staleness is content-based."""

from __future__ import annotations

import dataclasses
import shutil
import zipfile
from pathlib import Path

import pytest

from controller_fmu.build import SPEC as CONTROLLER_SPEC
from fmukit.build import STAMP, is_stale, read_stamp, source_hash
from plant_fmu.build import SPEC as PLANT_SPEC

_REPO = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("spec, fixture", [(PLANT_SPEC, "plant_fmu_path"),
                                           (CONTROLLER_SPEC, "controller_fmu_path")])
def test_built_fmu_carries_its_sources_and_their_stamp(spec, fixture, request):
    """A freshly built FMU packs fmukit, its slave script and packages; its stamp is the
    hash of exactly the files packed under resources/, so it is not stale."""
    fmu = request.getfixturevalue(fixture)
    files = spec.files()
    with zipfile.ZipFile(fmu) as z:
        packed = {n.removeprefix("resources/"): z.read(n) for n in z.namelist()
                  if n.startswith("resources/") and not n.startswith("resources/pythonfmu/")
                  and n not in (STAMP, "resources/slavemodule.txt")}
    assert fmu.name == f"{spec.name}.fmu"
    assert "fmukit/slave.py" in packed and f"{spec.script}.py" in packed
    assert packed == files
    assert read_stamp(fmu) == source_hash(files) and not is_stale(fmu, files)


def test_an_edited_source_makes_the_fmu_stale(plant_fmu_path, tmp_path):
    """With the sources copied to a tmp dir, the FMU is fresh against the copy; editing
    one copied file (plant_fmu or fmukit) changes the hash and makes it stale."""
    for pkg in ("plant_fmu", "fmukit"):
        shutil.copytree(_REPO / pkg, tmp_path / pkg,
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    spec = dataclasses.replace(PLANT_SPEC, root=tmp_path, packages=("plant_fmu", "fmukit"))
    assert not is_stale(plant_fmu_path, spec.files())
    for edited in ("plant_fmu/contacts.py", "fmukit/slave.py"):
        path = tmp_path / edited
        original = path.read_bytes()
        path.write_bytes(original + b"# edited\n")
        assert is_stale(plant_fmu_path, spec.files()), edited
        path.write_bytes(original)
        assert not is_stale(plant_fmu_path, spec.files())


def test_stamp_ignores_modification_times_and_caches(plant_fmu_path, tmp_path):
    """Touching a source or adding __pycache__ leaves the FMU fresh; a missing or
    stamp-less file is stale."""
    shutil.copytree(_REPO / "plant_fmu", tmp_path / "plant_fmu",
                    ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    spec = dataclasses.replace(PLANT_SPEC, root=tmp_path)
    (tmp_path / "plant_fmu" / "plant.py").touch()
    (tmp_path / "plant_fmu" / "__pycache__").mkdir()
    (tmp_path / "plant_fmu" / "__pycache__" / "plant.cpython-311.pyc").write_bytes(b"x")
    assert not is_stale(plant_fmu_path, spec.files())
    assert is_stale(tmp_path / "missing.fmu", spec.files())
    bare = tmp_path / "bare.fmu"
    with zipfile.ZipFile(plant_fmu_path) as zin, zipfile.ZipFile(bare, "w") as zout:
        for info in zin.infolist():
            if info.filename != STAMP:
                zout.writestr(info.filename, zin.read(info.filename))
    assert read_stamp(bare) is None and is_stale(bare, spec.files())


def test_ensure_built_rebuilds_a_stale_dist_fmu(plant_fmu_path, tmp_path):
    """ensure_built replaces a dist FMU whose stamp differs from the current sources (a
    newer modification time does not save it) and reuses the rebuilt one untouched."""
    from orchestrator.exo.scenario.build import ensure_built

    target = tmp_path / "dist" / "ExoPlant.fmu"
    target.parent.mkdir()
    with zipfile.ZipFile(plant_fmu_path) as zin, zipfile.ZipFile(target, "w") as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            zout.writestr(info.filename, b"sha256:old\n" if info.filename == STAMP else data)
    assert ensure_built(target, "plant_fmu.build") == target
    assert read_stamp(target) == source_hash(PLANT_SPEC.files())
    mtime = target.stat().st_mtime_ns
    assert ensure_built(target, "plant_fmu.build") == target
    assert target.stat().st_mtime_ns == mtime

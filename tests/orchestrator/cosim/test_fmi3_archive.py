"""Untrusted FMI 3.0 archives: the same checks and one-line errors as FMI 2.0 ones
(tests/orchestrator/cosim/test_fmu_archive.py), with FMI 3's binary directory."""

from __future__ import annotations

import zipfile
from collections.abc import Callable
from pathlib import Path

import pytest

from orchestrator.cosim.fmu_archive import binary_entry_name, extract_fmu
from orchestrator.cosim.fmu_component import FMUComponent
from tests.fmi3_slaves import build_fmi3_slave

from .test_fmu_archive import box, rejected, variant  # noqa: F401 (box: a fixture)

BINARY = binary_entry_name("Doubler3", "3.0")
XML = "modelDescription.xml"


@pytest.fixture(scope="module")
def real_fmu3(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real pythonfmu3-built FMI 3.0 FMU (``Doubler3``: y = 2 u)."""
    return build_fmi3_slave(tmp_path_factory.mktemp("fmu3"), "Doubler3",
                            "self.y = 2.0 * self.u")


def md_text(fmu: Path) -> str:
    """The FMU's model description."""
    with zipfile.ZipFile(fmu) as zf:
        return zf.read(XML).decode()


def test_real_fmu3_extracts_and_runs(real_fmu3: Path, box: Path) -> None:  # noqa: F811
    """The FMI 3 archive passes the checks, its binary is binaries/x86_64-linux/, and it
    runs under the master's component (y = 2 u)."""
    assert BINARY == "binaries/x86_64-linux/Doubler3.so"
    md = extract_fmu(real_fmu3, box)
    assert md.fmiVersion == "3.0" and md.coSimulation.modelIdentifier == "Doubler3"
    with FMUComponent("d", real_fmu3) as c:
        c.bind(["u"], ["y"])
        c.setup(0.0, None)
        c.initialize()
        c.u[0] = 1.5
        c.write_inputs()
        assert c.do_step(0.0, 0.1)
        c.read_outputs()
        assert c.y[0] == 3.0


@pytest.mark.parametrize("edit, words", [
    (lambda t: t[: len(t) // 2], "not valid XML"),
    (lambda t: t.replace('fmiVersion="3.0"', 'fmiVersion="3.9"'), "FMI version '3.9'"),
    (lambda t: t.replace("<CoSimulation", "<ModelExchange"), "Model-Exchange-only"),
    (lambda t: t.replace('modelIdentifier="Doubler3"', 'modelIdentifier="../x"'),
     "not a plain identifier"),
    (lambda t: t.replace("<fmiModelDescription", '<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">]>'
                         "<fmiModelDescription", 1), "DOCTYPE"),
    (lambda t: t.replace(' instantiationToken="', ' token="'), "rejected by fmpy"),
])
def test_bad_model_description(real_fmu3: Path, box: Path, tmp_path: Path,  # noqa: F811
                               edit: Callable[[str], str], words: str) -> None:
    """Invalid XML, an unknown 3.x version, ME-only, odd identifier, DTD, schema errors in an
    FMI 3 archive: one-line errors naming modelDescription.xml."""
    text = md_text(real_fmu3)
    if words == "DOCTYPE":
        text = text.split("?>", 1)[1]
    fmu = variant(real_fmu3, tmp_path / "md.fmu", replace={XML: edit(text).encode()})
    err = rejected(fmu, box, tmp_path)
    assert words in err.problem and err.entry == XML


def test_fmi3_binary_in_the_fmi2_directory_is_refused(real_fmu3: Path, box: Path,  # noqa: F811
                                                      tmp_path: Path) -> None:
    """An FMI 3 FMU whose library sits in binaries/linux64/ (the FMI 2 name) is refused,
    naming the FMI 3 entry expected and the platforms present."""
    with zipfile.ZipFile(real_fmu3) as zf:
        lib = zf.read(BINARY)
    fmu = variant(real_fmu3, tmp_path / "nobin.fmu", drop=lambda n: n == BINARY,
                  extra=[("binaries/linux64/Doubler3.so", lib)])
    err = rejected(fmu, box, tmp_path)
    assert err.entry == BINARY and "no FMI 3.0 binary" in err.problem
    assert "x86_64-linux" in err.problem and "linux64" in err.problem


@pytest.mark.parametrize("kind", ["zip-slip", "no-binary", "fmi-1"])
def test_cli_gives_one_line(real_fmu3: Path, tmp_path: Path, kind: str,
                            capsys: pytest.CaptureFixture[str]) -> None:
    """`exocosim simulate` on a bad FMI 3 archive exits 1 with one line naming the archive
    entry, and no traceback."""
    from orchestrator.cli import main
    if kind == "zip-slip":
        fmu = variant(real_fmu3, tmp_path / "slip.fmu", extra=[("../../slipped.txt", b"x")])
        words = "'..' path component"
    elif kind == "no-binary":
        fmu = variant(real_fmu3, tmp_path / "nobin.fmu", drop=lambda n: n == BINARY)
        words = f"entry {BINARY!r}: no FMI 3.0 binary for this platform (x86_64-linux)"
    else:
        text = md_text(real_fmu3).replace('fmiVersion="3.0"', 'fmiVersion="1.0"')
        fmu = variant(real_fmu3, tmp_path / "v1.fmu", replace={XML: text.encode()})
        words = "FMI 1.0 FMU (fmiVersion='1.0'); only FMI 2.0 and 3.0 are supported"
    status = main(["simulate", str(fmu), "--stop", "0.01", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert status == 1 and len(err.splitlines()) == 1, err
    assert words in err and str(fmu) in err and "Traceback" not in err

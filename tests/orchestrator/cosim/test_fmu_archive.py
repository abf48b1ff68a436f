"""Untrusted FMU archives: :func:`orchestrator.cosim.fmu_archive.extract_fmu` (issue 8).

Every bad archive is a real zip written with :mod:`zipfile` (headers patched by hand where a
lying size or offset is needed); the good one is a real FMU built by pythonfmu. Each
rejection test also checks that nothing appeared outside (or inside) the destination.
"""

from __future__ import annotations

import os
import stat
import struct
import subprocess
import sys
import tempfile
import textwrap
import warnings
import zipfile
from collections.abc import Callable
from pathlib import Path

import fmpy
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pythonfmu.builder import FmuBuilder

from orchestrator.cosim.fmu_archive import (
    MAX_ENTRIES,
    MAX_TOTAL_SIZE,
    ArchiveLimits,
    FMUArchiveError,
    binary_entry_name,
    check_fmu,
    extract_fmu,
)

SLAVE = textwrap.dedent('''
    from pythonfmu import Fmi2Causality, Fmi2Slave, Real

    class Doubler(Fmi2Slave):
        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.u = 0.0
            self.y = 0.0
            self.register_variable(Real("u", causality=Fmi2Causality.input))
            self.register_variable(Real("y", causality=Fmi2Causality.output))

        def do_step(self, current_time, step_size):
            self.y = 2.0 * self.u
            return True
''')
BINARY = binary_entry_name("Doubler")
XML = "modelDescription.xml"


@pytest.fixture(scope="module")
def real_fmu(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real pythonfmu-built FMU (``Doubler``: y = 2 u)."""
    folder = tmp_path_factory.mktemp("fmu")
    script = folder / "Doubler.py"
    script.write_text(SLAVE)
    return Path(FmuBuilder.build_FMU(script, dest=folder))


@pytest.fixture()
def box(tmp_path: Path) -> Path:
    """A private, empty extraction directory inside ``tmp_path/box``."""
    (tmp_path / "box").mkdir()
    return Path(tempfile.mkdtemp(dir=tmp_path / "box"))


def entries(fmu: Path) -> list[tuple[zipfile.ZipInfo, bytes]]:
    """All entries of an archive with their data."""
    with zipfile.ZipFile(fmu) as zf:
        return [(info, zf.read(info)) for info in zf.infolist()]


def rezip(out: Path, items: list[tuple[zipfile.ZipInfo | str, bytes]],
          compression: int = zipfile.ZIP_DEFLATED) -> Path:
    """Write ``items`` into a new zip ``out`` (duplicate-name warnings silenced)."""
    with warnings.catch_warnings(), zipfile.ZipFile(out, "w", compression) as zf:
        warnings.simplefilter("ignore", UserWarning)
        for name, data in items:
            zf.writestr(name, data)
    return out


def variant(real_fmu: Path, out: Path, *, drop: Callable[[str], bool] = lambda n: False,
            replace: dict[str, bytes] | None = None,
            extra: list[tuple[zipfile.ZipInfo | str, bytes]] = ()) -> Path:
    """The real FMU with entries dropped, replaced or appended."""
    replace = replace or {}
    items = [(info.filename, replace.get(info.filename, data))
             for info, data in entries(real_fmu) if not drop(info.filename)]
    return rezip(out, items + list(extra))


def patch_central(archive: Path, name: str, *, size: int | None = None,
                  offset: int | None = None) -> None:
    """Overwrite the declared uncompressed size / local-header offset of ``name``."""
    raw = bytearray(archive.read_bytes())
    pos = raw.find(b"PK\x01\x02")  # first central-directory record
    encoded = name.encode()
    while pos >= 0:
        name_len = struct.unpack_from("<H", raw, pos + 28)[0]
        if raw[pos + 46:pos + 46 + name_len] == encoded:
            if size is not None:
                struct.pack_into("<I", raw, pos + 24, size)
            if offset is not None:
                struct.pack_into("<I", raw, pos + 42, offset)
            archive.write_bytes(bytes(raw))
            return
        pos = raw.find(b"PK\x01\x02", pos + 4)
    raise LookupError(name)


def snapshot(root: Path, dest: Path) -> list[str]:
    """Every path below ``root`` outside ``dest``."""
    return sorted(str(p) for p in root.rglob("*") if dest not in (p, *p.parents))


def rejected(fmu: Path, dest: Path, root: Path, **kwargs: object) -> FMUArchiveError:
    """Run extract_fmu expecting rejection; check nothing changed outside and dest is empty."""
    before = snapshot(root, dest)
    with pytest.raises(FMUArchiveError) as info:
        extract_fmu(fmu, dest, **kwargs)  # type: ignore[arg-type]
    assert snapshot(root, dest) == before
    assert os.listdir(dest) == []
    assert "\n" not in str(info.value)
    return info.value


def test_real_fmu_extracts_identically(real_fmu: Path, box: Path) -> None:
    """A genuine pythonfmu FMU passes, and every extracted file equals its archive entry."""
    md = extract_fmu(real_fmu, box)
    assert md.fmiVersion == "2.0" and md.coSimulation.modelIdentifier == "Doubler"
    assert [v.name for v in md.modelVariables] == ["u", "y"]
    for info, data in entries(real_fmu):
        path = box / info.filename
        assert path.is_file() and not path.is_symlink()
        assert path.read_bytes() == data


def test_extracted_fmu_runs(real_fmu: Path, box: Path) -> None:
    """fmpy simulates the extracted directory and gets y = 2 u (runs in a child process)."""
    extract_fmu(real_fmu, box)
    code = ("import fmpy, sys; r = fmpy.simulate_fmu(sys.argv[1], stop_time=0.01, "
            "output_interval=0.01, start_values={'u': 1.25}); print('Y', r['y'][-1], flush=True)")
    run = subprocess.run([sys.executable, "-c", code, str(box)], capture_output=True, text=True,
                         timeout=120, check=False)
    assert "Y 2.5" in run.stdout, run.stderr  # exit status ignored: pythonfmu's exit crash


@pytest.mark.parametrize("name, words", [
    ("/ABS/evil.txt", "absolute path"),
    ("../evil.txt", "'..'"),
    ("resources/../../evil.txt", "'..'"),
    ("C:/evil.txt", "drive letter"),
    ("..\\evil.txt", "backslash"),
    ("resources\\..\\..\\evil.txt", "backslash"),
    ("resources//evil.txt", "empty or '.'"),
    ("./evil.txt", "empty or '.'"),
    ("evil\n.txt", "control character"),
])
def test_bad_entry_names(real_fmu: Path, box: Path, tmp_path: Path, name: str,
                         words: str) -> None:
    """Absolute, drive-letter, '..', backslash, '.'/empty and control-char names are refused."""
    name = name.replace("/ABS", str(tmp_path / "box"))
    fmu = variant(real_fmu, tmp_path / "bad.fmu", extra=[(name, b"pwned")])
    err = rejected(fmu, box, tmp_path)
    assert words in err.problem and err.entry == name and repr(name) in str(err)
    assert not (tmp_path / "box" / "evil.txt").exists() and not (tmp_path / "evil.txt").exists()


def test_symlink_entry_and_write_through_it(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A symlink entry (mode in external_attr) and a file 'through' it are refused."""
    link = zipfile.ZipInfo("resources/link")
    link.external_attr = (stat.S_IFLNK | 0o777) << 16
    fmu = variant(real_fmu, tmp_path / "link.fmu",
                  extra=[(link, str(tmp_path).encode()), ("resources/link/evil.txt", b"x")])
    err = rejected(fmu, box, tmp_path)
    found = {p: e for e, p in err.problems}
    assert err.entry == "resources/link" and "symbolic link" in err.problem
    assert found["parent 'resources/link' is a file, not a directory"] == "resources/link/evil.txt"
    assert not (tmp_path / "evil.txt").exists()


def test_special_file_entry(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A FIFO / device entry (non-regular Unix mode) is refused."""
    fifo = zipfile.ZipInfo("resources/pipe")
    fifo.external_attr = (stat.S_IFIFO | 0o644) << 16
    err = rejected(variant(real_fmu, tmp_path / "fifo.fmu", extra=[(fifo, b"")]), box, tmp_path)
    assert err.entry == "resources/pipe" and "special file" in err.problem


def test_duplicate_names(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A second entry with the same name (which would overwrite the first) is refused."""
    fmu = variant(real_fmu, tmp_path / "dup.fmu", extra=[(BINARY, b"\x7fELF trojan")])
    err = rejected(fmu, box, tmp_path)
    assert err.entry == BINARY and "duplicate" in err.problem


def test_all_problems_reported(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """Several bad entries are all listed in .problems; the message counts the others."""
    fmu = variant(real_fmu, tmp_path / "many.fmu",
                  extra=[("../a", b""), ("/b", b""), ("c\\d", b"")])
    err = rejected(fmu, box, tmp_path)
    assert [e for e, _ in err.problems] == ["../a", "/b", "c\\d"]
    assert str(err).endswith("(and 2 more problems)")


def test_entry_count_bomb(box: Path, tmp_path: Path) -> None:
    """MAX_ENTRIES + 1 tiny entries are refused by count, before anything is written."""
    fmu = tmp_path / "count.fmu"
    with zipfile.ZipFile(fmu, "w") as zf:
        for i in range(MAX_ENTRIES + 1):
            zf.writestr(f"{i:x}", b"")
    err = rejected(fmu, box, tmp_path)
    assert f"{MAX_ENTRIES + 1} entries" in err.problem


def test_declared_size_bomb(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """Entries whose declared sizes sum past MAX_TOTAL_SIZE are refused; the largest is named."""
    fmu = variant(real_fmu, tmp_path / "size.fmu",
                  extra=[(f"resources/blob{i}", b"z") for i in range(3)])
    each = MAX_TOTAL_SIZE // 3 + 1  # no single entry is over the limit, their sum is
    for i in range(3):
        patch_central(fmu, f"resources/blob{i}", size=each)
    err = rejected(fmu, box, tmp_path)
    assert "declared unpacked size" in err.problem and err.entry == "resources/blob0"
    assert str(3 * each + sum(i.file_size for i, _ in entries(real_fmu))) in err.problem


def test_compression_ratio_bomb(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A 4 MiB run of zeros deflated to ~4 kB (ratio ~1000) is refused by the ratio guard."""
    fmu = variant(real_fmu, tmp_path / "ratio.fmu", extra=[("resources/zeros", bytes(4 << 20))])
    assert fmu.stat().st_size < 400_000
    err = rejected(fmu, box, tmp_path)
    assert err.entry == "resources/zeros" and "compression ratio" in err.problem


def test_overlapping_entries(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """Two central-directory records pointing at the same local data are refused."""
    fmu = variant(real_fmu, tmp_path / "overlap.fmu",
                  extra=[("resources/a", b"A" * 100), ("resources/b", b"B" * 100)])
    with zipfile.ZipFile(fmu) as zf:
        offset_a = zf.getinfo("resources/a").header_offset
    patch_central(fmu, "resources/b", offset=offset_a)
    err = rejected(fmu, box, tmp_path)
    assert "overlaps" in err.problem and err.entry in ("resources/a", "resources/b")


def test_lying_small_size_leaves_dest_empty(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """An entry declaring fewer bytes than it holds fails its CRC; dest is emptied again."""
    fmu = variant(real_fmu, tmp_path / "lie.fmu", extra=[("resources/zlie", os.urandom(5000))])
    patch_central(fmu, "resources/zlie", size=10)
    err = rejected(fmu, box, tmp_path)
    assert err.entry == "resources/zlie" and "cannot unpack" in err.problem


def test_text_file_renamed(box: Path, tmp_path: Path) -> None:
    """A text file renamed .fmu is 'not a zip archive'."""
    fmu = tmp_path / "notes.fmu"
    fmu.write_text("just some text, not a zip\n")
    err = rejected(fmu, box, tmp_path)
    assert "not a zip archive" in err.problem and err.path == str(fmu)


def test_missing_file(box: Path, tmp_path: Path) -> None:
    """A path that does not exist gives a one-line FMUArchiveError naming it."""
    err = rejected(tmp_path / "nope.fmu", box, tmp_path)
    assert "cannot open" in err.problem and "nope.fmu" in str(err)


def test_no_model_description(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A zip without modelDescription.xml is refused."""
    fmu = variant(real_fmu, tmp_path / "nomd.fmu", drop=lambda n: n == XML)
    err = rejected(fmu, box, tmp_path)
    assert "missing" in err.problem and XML in err.problem


def md_text(real_fmu: Path) -> str:
    """The real FMU's model description."""
    with zipfile.ZipFile(real_fmu) as zf:
        return zf.read(XML).decode()


@pytest.mark.parametrize("edit, words", [
    (lambda t: t[: len(t) // 2], "not valid XML"),
    (lambda t: t.replace('fmiVersion="2.0"', 'fmiVersion="1.0"'), "FMI 1.0"),
    (lambda t: t.replace('fmiVersion="2.0"', 'fmiVersion="4.0"'), "FMI version '4.0'"),
    (lambda t: t.replace("<CoSimulation", "<ModelExchange"), "Model-Exchange-only"),
    (lambda t: t.replace('modelIdentifier="Doubler"', 'modelIdentifier="../x"'),
     "not a plain identifier"),
    (lambda t: t.replace("<fmiModelDescription", '<!DOCTYPE x [<!ENTITY a "aaaaaaaaaa">]>'
                         "<fmiModelDescription", 1), "DOCTYPE"),
    (lambda t: t.replace(' guid="', ' guidx="'), "rejected by fmpy"),
])
def test_bad_model_description(real_fmu: Path, box: Path, tmp_path: Path,
                               edit: Callable[[str], str], words: str) -> None:
    """Invalid XML, FMI 1.0/4.0, ME-only, odd identifier, DTD, schema errors: one-line errors
    (FMI 3.0 archives: tests/orchestrator/cosim/test_fmi3_archive.py)."""
    text = md_text(real_fmu)
    if words == "DOCTYPE":
        text = text.split("?>", 1)[1]
    fmu = variant(real_fmu, tmp_path / "md.fmu", replace={XML: edit(text).encode()})
    err = rejected(fmu, box, tmp_path)
    assert words in err.problem and err.entry == XML


def test_check_fmu_writes_nothing(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """check_fmu returns the modelIdentifier of a genuine FMU without writing a file, and
    refuses a bad entry name and a missing binary with extract_fmu's error."""
    before = snapshot(tmp_path, box)
    assert check_fmu(real_fmu) == "Doubler"
    assert snapshot(tmp_path, box) == before and os.listdir(box) == []
    bad = variant(real_fmu, tmp_path / "bad.fmu", extra=[("../evil.txt", b"pwned")])
    nobin = variant(real_fmu, tmp_path / "nobin.fmu", drop=lambda n: n == BINARY)
    for fmu in (bad, nobin):
        with pytest.raises(FMUArchiveError) as info:
            check_fmu(fmu)
        assert (info.value.entry, info.value.problem) == (rejected(fmu, box, tmp_path).entry,
                                                           rejected(fmu, box, tmp_path).problem)


def test_missing_platform_binary(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """An FMU without binaries/<platform>/<id><ext> is refused, naming the expected entry."""
    fmu = variant(real_fmu, tmp_path / "nobin.fmu", drop=lambda n: n == BINARY)
    err = rejected(fmu, box, tmp_path)
    assert err.entry == BINARY and fmpy.platform in err.problem and "win64" in err.problem


def test_dest_must_be_private_and_empty(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A non-empty, group-writable or symlinked destination is refused and left untouched."""
    (box / "keep").write_text("x")
    with pytest.raises(FMUArchiveError, match="not empty"):
        extract_fmu(real_fmu, box)
    assert os.listdir(box) == ["keep"]
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(0o777)
    with pytest.raises(FMUArchiveError, match="writable by others"):
        extract_fmu(real_fmu, shared)
    (tmp_path / "alias").symlink_to(shared)
    with pytest.raises(FMUArchiveError, match="symlink"):
        extract_fmu(real_fmu, tmp_path / "alias")
    assert os.listdir(shared) == []


def test_limits_are_configurable(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """Tighter ArchiveLimits reject the real FMU (17 entries, ~660 kB) by count and by size."""
    n = len(entries(real_fmu))
    err = rejected(real_fmu, box, tmp_path, limits=ArchiveLimits(max_entries=n - 1))
    assert f"{n} entries" in err.problem
    err = rejected(real_fmu, box, tmp_path, limits=ArchiveLimits(max_total_size=1000))
    assert err.entry == BINARY or err.entry.startswith("binaries/")
    with pytest.raises(ValueError, match="max_entries"):
        ArchiveLimits(max_entries=0)


@pytest.mark.parametrize("name", ["../evil.txt", "/ABS/evil.txt", "resources/./../../evil.txt"])
def test_writer_refuses_escape_without_name_check(real_fmu: Path, box: Path, tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch,
                                                  name: str) -> None:
    """With the up-front entry check switched off, the writer itself still refuses to escape."""
    import orchestrator.cosim.fmu_archive.extract as module
    monkeypatch.setattr(module, "check_entries", lambda *args, **kwargs: None)
    name = name.replace("/ABS", str(tmp_path / "box"))
    fmu = variant(real_fmu, tmp_path / "bad.fmu", extra=[(name, b"pwned")])
    err = rejected(fmu, box, tmp_path)
    assert err.entry == name and "cannot unpack" in err.problem


def test_writer_never_creates_links(real_fmu: Path, box: Path, tmp_path: Path,
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """With the entry check off, a symlink entry is written as a plain file, never a link."""
    import orchestrator.cosim.fmu_archive.extract as module
    monkeypatch.setattr(module, "check_entries", lambda *args, **kwargs: None)
    link = zipfile.ZipInfo("resources/link")
    link.external_attr = (stat.S_IFLNK | 0o777) << 16
    extract_fmu(variant(real_fmu, tmp_path / "l.fmu", extra=[(link, b"/etc/passwd")]), box)
    written = box / "resources" / "link"
    assert not written.is_symlink() and written.read_bytes() == b"/etc/passwd"


def test_directory_entries_and_unicode_names_accepted(real_fmu: Path, box: Path,
                                                      tmp_path: Path) -> None:
    """Explicit directory entries (as `zip -r` writes) and UTF-8 names are not false alarms."""
    dirs = []
    for name in ("binaries/", f"binaries/{fmpy.platform}/", "resources/", "resources/données/"):
        info = zipfile.ZipInfo(name)
        info.external_attr = (stat.S_IFDIR | 0o755) << 16
        dirs.append((info, b""))
    fmu = rezip(tmp_path / "dirs.fmu", dirs + [(i.filename, d) for i, d in entries(real_fmu)]
                + [("resources/données/résumé.txt", "é".encode())])
    md = extract_fmu(fmu, box)
    assert md.coSimulation.modelIdentifier == "Doubler"
    assert (box / "resources" / "données" / "résumé.txt").read_text() == "é"


@settings(max_examples=150, deadline=2000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(flips=st.lists(st.tuples(st.booleans(), st.floats(0, 1, exclude_max=True),
                                st.integers(0, 255)), min_size=1, max_size=8),
       cut=st.one_of(st.none(), st.floats(0.5, 1, exclude_max=True)))
def test_corrupted_archives_fail_cleanly(real_fmu: Path, tmp_path: Path,
                                         flips: list[tuple[bool, float, int]],
                                         cut: float | None) -> None:
    """Random byte flips / truncation of a real FMU: a ModelDescription or FMUArchiveError only."""
    raw = bytearray(real_fmu.read_bytes())
    tail = 4096  # central directory + end record of this archive live in the last ~2 kB
    for in_tail, where, value in flips:
        pos = len(raw) - tail + int(where * tail) if in_tail else int(where * len(raw))
        raw[pos] = value
    if cut is not None:
        raw = raw[: int(cut * len(raw))]
    with tempfile.TemporaryDirectory(dir=tmp_path) as work:
        fmu = Path(work) / "fuzz.fmu"
        fmu.write_bytes(bytes(raw))
        dest = Path(tempfile.mkdtemp(dir=work))
        before = snapshot(Path(work), dest)
        try:
            extract_fmu(fmu, dest)
        except FMUArchiveError as err:
            assert "\n" not in str(err) and os.listdir(dest) == []
        assert snapshot(Path(work), dest) == before


@settings(max_examples=100, deadline=2000, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(edits=st.lists(st.tuples(st.floats(0, 1, exclude_max=True),
                                st.sampled_from(list(b'<>/="\' &;!?-x0.:\x00\xff'))),
                      min_size=1, max_size=6))
def test_mangled_model_description_fails_cleanly(real_fmu: Path, tmp_path: Path,
                                                 edits: list[tuple[float, int]]) -> None:
    """Random byte edits of modelDescription.xml: a ModelDescription or FMUArchiveError only."""
    xml = bytearray(md_text(real_fmu).encode())
    for where, value in edits:
        xml[int(where * len(xml))] = value
    with tempfile.TemporaryDirectory(dir=tmp_path) as work:
        fmu = variant(real_fmu, Path(work) / "md.fmu", replace={XML: bytes(xml)})
        dest = Path(tempfile.mkdtemp(dir=work))
        try:
            md = extract_fmu(fmu, dest)
        except FMUArchiveError as err:
            assert "\n" not in str(err) and os.listdir(dest) == []
        else:
            assert md.fmiVersion == "2.0" and md.coSimulation is not None


def test_error_pickles(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """FMUArchiveError survives pickling with all its data (workers send errors back)."""
    import pickle
    fmu = variant(real_fmu, tmp_path / "p.fmu", extra=[("../a", b""), ("/b", b"")])
    err = rejected(fmu, box, tmp_path)
    back = pickle.loads(pickle.dumps(err))
    assert type(back) is FMUArchiveError and str(back) == str(err)
    assert (back.path, back.entry, back.problem, back.problems) == \
        (err.path, err.entry, err.problem, err.problems)


def test_cli_rejects_zip_slip(real_fmu: Path, tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    """`exocosim simulate` on a zip-slip FMU exits 1 with one line naming the entry."""
    from orchestrator.cli import main
    fmu = variant(real_fmu, tmp_path / "slip.fmu", extra=[("../../slipped.txt", b"x")])
    before = sorted(tmp_path.parent.iterdir())
    status = main(["simulate", str(fmu), "--stop", "0.01", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert status == 1 and len(err.splitlines()) == 1
    assert "'../../slipped.txt'" in err and "'..' path component" in err
    assert sorted(tmp_path.parent.iterdir()) == before
    assert not (tmp_path.parent / "slipped.txt").exists()


def test_overlong_name_fails_cleanly(real_fmu: Path, box: Path, tmp_path: Path) -> None:
    """A 300-byte path component (> NAME_MAX) is a one-line error and leaves dest empty."""
    name = "resources/" + "n" * 300
    err = rejected(variant(real_fmu, tmp_path / "long.fmu", extra=[(name, b"x")]), box, tmp_path)
    assert err.entry == name and "cannot unpack" in err.problem

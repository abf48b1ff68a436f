"""Safe extraction and validation of untrusted FMU archives (FMI 2.0 Co-Simulation only).

``zipfile.extractall`` (which ``fmpy.extract`` uses) trusts an archive's entry names, types
and sizes. :func:`extract_fmu` instead (1) checks every entry **before writing anything**
(absolute paths, drive letters, ``..``/``.``/empty components, backslashes, control
characters, symlinks and special files, duplicates, files used as directories,
encryption, overlapping data, entry count, declared size, compression ratio); (2) checks
``modelDescription.xml`` inside the archive (bounded size, hardened parser, no DOCTYPE,
FMI 2.0, ``CoSimulation``, plain ``modelIdentifier``, a binary for this platform);
(3) extracts into an empty private ``dest`` through directory descriptors with
``O_NOFOLLOW | O_EXCL``, streaming each entry up to its declared size; (4) verifies that
exactly the archive's files, none a link, were written inside ``dest``; (5) returns
``fmpy.read_model_description(dest)``. Every failure is an :class:`FMUArchiveError`
(``ValueError``) whose one-line message names the archive and the entry.

None of this makes an FMU safe to *run*: loading it executes its native code (and, for
pythonfmu FMUs, its Python) in this process.
"""

from __future__ import annotations

import lzma
import os
import re
import shutil
import stat
import struct
import zipfile
import zlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import fmpy
from fmpy.model_description import ModelDescription
from lxml import etree

__all__ = [
    "DEFAULT_LIMITS",
    "MAX_COMPRESSION_RATIO",
    "MAX_ENTRIES",
    "MAX_MODEL_DESCRIPTION_SIZE",
    "MAX_TOTAL_SIZE",
    "RATIO_CHECK_MIN_SIZE",
    "ArchiveLimits",
    "FMUArchiveError",
    "binary_entry_name",
    "extract_archive",
    "extract_fmu",
]

MAX_TOTAL_SIZE: int = 2 * 1024**3
"""Largest total declared unpacked size of all entries [byte] (2 GiB)."""
MAX_ENTRIES: int = 100_000
"""Largest number of entries (files and directories) in an archive."""
MAX_COMPRESSION_RATIO: float = 200.0
"""Largest unpacked/packed size ratio of one entry (deflate peaks at ~1030 on zeros)."""
RATIO_CHECK_MIN_SIZE: int = 1024**2
"""Entries smaller than this unpacked size [byte] (1 MiB) are exempt from the ratio guard."""
MAX_MODEL_DESCRIPTION_SIZE: int = 64 * 1024**2
"""Largest ``modelDescription.xml`` [byte] (64 MiB) read into memory for validation."""

_CHUNK = 1024**2  # [byte] copy buffer
_LOCAL_HEADER_MIN = 30  # [byte] fixed part of a zip local file header
_SUPPORTED_COMPRESSION = frozenset(
    {zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED, zipfile.ZIP_BZIP2, zipfile.ZIP_LZMA})
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")
_XML = "modelDescription.xml"
_READ_ERRORS = (  # what zipfile and its decompressors raise on a corrupt archive
    zipfile.BadZipFile, zlib.error, lzma.LZMAError, struct.error, OSError, EOFError,
    ValueError, LookupError, NotImplementedError, RuntimeError)


class FMUArchiveError(ValueError):
    """An FMU archive is unsafe or not a usable FMI 2.0 Co-Simulation FMU.

    Attributes
    ----------
    path : str
        The archive (or destination directory) concerned.
    entry : str or None
        The first offending archive entry, ``None`` if the problem is not about one entry.
    problem : str
        What is wrong with it.
    problems : tuple of (str or None, str)
        Every ``(entry, problem)`` found by the same check (the message shows the first).
    """

    def __init__(self, path: str | os.PathLike[str],
                 problems: Sequence[tuple[str | None, str]]) -> None:
        if not problems:
            raise ValueError("FMUArchiveError needs at least one problem")
        self.path = os.fspath(path)
        self.problems = tuple(problems)
        self.entry, self.problem = self.problems[0]
        where = f"entry {self.entry!r}: " if self.entry is not None else ""
        more = len(self.problems) - 1
        tail = f" (and {more} more problem{'s' if more > 1 else ''})" if more else ""
        super().__init__(f"{self.path}: {where}{self.problem}{tail}")

    def __reduce__(self) -> tuple[type, tuple[str, tuple[tuple[str | None, str], ...]]]:
        """Pickle with the constructor's arguments (errors cross process boundaries)."""
        return (type(self), (self.path, self.problems))


@dataclass(frozen=True, kw_only=True)
class ArchiveLimits:
    """Zip-bomb thresholds applied before anything is unpacked.

    Parameters
    ----------
    max_total_size : int
        Largest sum of the entries' declared unpacked sizes [byte].
    max_entries : int
        Largest number of entries [-].
    max_compression_ratio : float
        Largest unpacked/packed ratio of one entry of at least ``ratio_check_min_size`` [-].
    ratio_check_min_size : int
        Unpacked size [byte] below which the ratio guard does not apply.
    """

    max_total_size: int = MAX_TOTAL_SIZE
    max_entries: int = MAX_ENTRIES
    max_compression_ratio: float = MAX_COMPRESSION_RATIO
    ratio_check_min_size: int = RATIO_CHECK_MIN_SIZE

    def __post_init__(self) -> None:
        for name in ("max_total_size", "max_entries", "max_compression_ratio"):
            if not getattr(self, name) > 0:
                raise ValueError(f"ArchiveLimits.{name} must be > 0, got {getattr(self, name)!r}")
        if self.ratio_check_min_size < 0:
            raise ValueError("ArchiveLimits.ratio_check_min_size must be >= 0")


DEFAULT_LIMITS = ArchiveLimits()


def binary_entry_name(model_identifier: str) -> str:
    """Archive path of the shared library this platform loads, e.g. ``binaries/linux64/X.so``."""
    return f"binaries/{fmpy.platform}/{model_identifier}{fmpy.sharedLibraryExtension}"


def _is_dir(info: zipfile.ZipInfo) -> bool:
    """Whether an entry is a directory (``ZipInfo.is_dir`` fails on an empty name)."""
    return info.filename.endswith("/")


def _name_problem(name: str) -> str | None:
    """Why an entry name is unsafe to use as a relative path, or ``None`` if it is fine."""
    if not name:
        return "empty name"
    if _CONTROL.search(name):
        return "control character (e.g. NUL or newline) in the name"
    if "\\" in name:
        return "backslash in the name (only '/' separates path components)"
    if name.startswith("/"):
        return "absolute path"
    if ":" in name:
        return "drive letter or ':' in the name"
    parts = name.rstrip("/").split("/") if name != "/" else [""]
    if any(part == ".." for part in parts):
        return "'..' path component (escapes the extraction directory)"
    if any(part in ("", ".") for part in parts):
        return "empty or '.' path component"
    return None


def _entry_problems(info: zipfile.ZipInfo, limits: ArchiveLimits) -> list[str]:
    """Problems of one entry that do not depend on the other entries."""
    problems = []
    name_problem = _name_problem(info.filename)
    if info.orig_filename != info.filename and name_problem is None:
        name_problem = "name altered by the zip reader (NUL byte or separator trick)"
    if name_problem:
        problems.append(name_problem)
    mode = info.external_attr >> 16
    kind = stat.S_IFMT(mode)
    if stat.S_ISLNK(mode):
        problems.append("symbolic link")
    elif kind not in (0, stat.S_IFREG, stat.S_IFDIR):
        problems.append(f"special file (Unix mode {oct(mode)})")
    if kind == stat.S_IFDIR and not _is_dir(info):
        problems.append("directory mode on a file name (no trailing '/')")
    if info.flag_bits & 0x1:
        problems.append("encrypted entry")
    if info.compress_type not in _SUPPORTED_COMPRESSION:
        problems.append(f"unsupported compression method {info.compress_type}")
    if info.compress_type == zipfile.ZIP_STORED and info.file_size != info.compress_size:
        problems.append(f"stored entry declares {info.file_size} bytes but holds "
                        f"{info.compress_size}")
    if _is_dir(info) and info.file_size:
        problems.append(f"directory entry with {info.file_size} bytes of data")
    ratio = info.file_size / max(info.compress_size, 1)
    if info.file_size >= limits.ratio_check_min_size and ratio > limits.max_compression_ratio:
        problems.append(f"compression ratio {ratio:.0f} > {limits.max_compression_ratio:g} "
                        f"(declared {info.file_size} bytes from {info.compress_size}; zip bomb?)")
    return problems


def _check_entries(path: str, infos: list[zipfile.ZipInfo], archive_size: int,
                   limits: ArchiveLimits) -> None:
    """Raise :class:`FMUArchiveError` listing every unsafe entry, before anything is written."""
    if len(infos) > limits.max_entries:
        problem = f"{len(infos)} entries > limit {limits.max_entries} (zip bomb?)"
        raise FMUArchiveError(path, [(None, problem)])
    total = sum(info.file_size for info in infos)
    if total > limits.max_total_size:
        biggest = max(infos, key=lambda info: info.file_size)
        problem = (f"declared unpacked size {total} bytes in total > limit "
                   f"{limits.max_total_size} (zip bomb?); largest entry {biggest.file_size} bytes")
        raise FMUArchiveError(path, [(biggest.filename, problem)])
    problems: list[tuple[str | None, str]] = []
    seen: dict[str, str] = {}
    files: set[str] = set()
    for info in infos:
        problems += [(info.filename, text) for text in _entry_problems(info, limits)]
        key = info.filename.rstrip("/")
        if key in seen:
            problems.append((info.filename, f"duplicate name (also {seen[key]!r})"))
        seen[key] = info.filename
        if not _is_dir(info):
            files.add(key)
    for key, name in seen.items():
        for parent in list(PurePosixPath(key).parents)[:-1]:
            if str(parent) in files:
                problems.append((name, f"parent {str(parent)!r} is a file, not a directory"))
                break
    problems += _overlap_problems(infos, archive_size)
    if problems:
        raise FMUArchiveError(path, problems)


def _overlap_problems(infos: list[zipfile.ZipInfo],
                      archive_size: int) -> list[tuple[str | None, str]]:
    """Entries whose data would overlap the next entry or the end (overlapping-file bombs)."""
    problems: list[tuple[str | None, str]] = []
    ordered = sorted(infos, key=lambda info: info.header_offset)
    for info, nxt in zip(ordered, ordered[1:] + [None]):
        codec = "utf-8" if info.flag_bits & 0x800 else "cp437"  # how the name was stored
        raw_name = len(info.orig_filename.encode(codec, errors="replace"))
        end = info.header_offset + _LOCAL_HEADER_MIN + raw_name + info.compress_size
        limit = nxt.header_offset if nxt is not None else archive_size
        if end > limit:
            other = f"entry {nxt.filename!r}" if nxt is not None else "the end of the archive"
            problem = f"data overlaps {other} (overlapping-entry zip bomb or truncated archive)"
            problems.append((info.filename, problem))
    return problems


def _check_model_description(path: str, zf: zipfile.ZipFile, names: set[str]) -> str:
    """Validate ``modelDescription.xml`` inside the archive; return the model identifier."""
    def fail(problem: str, entry: str | None = _XML) -> FMUArchiveError:
        return FMUArchiveError(path, [(entry, problem)])

    if _XML not in names:
        raise fail("missing: an FMU has modelDescription.xml at the top level", None)
    info = zf.getinfo(_XML)
    if info.file_size > MAX_MODEL_DESCRIPTION_SIZE:
        raise fail(f"{info.file_size} bytes > limit {MAX_MODEL_DESCRIPTION_SIZE}")
    with zf.open(info) as stream:
        data = stream.read(MAX_MODEL_DESCRIPTION_SIZE + 1)
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             huge_tree=False, remove_comments=True)
    try:
        root = etree.fromstring(data, parser)
    except etree.XMLSyntaxError as exc:
        line = str(exc).splitlines()[0] if str(exc) else "syntax error"
        raise fail(f"not valid XML: {line}") from None
    if root.getroottree().docinfo.internalDTD is not None or \
            root.getroottree().docinfo.doctype:
        raise fail("DOCTYPE / entity declarations are not allowed in a model description")
    if root.tag != "fmiModelDescription":
        raise fail(f"root element is <{root.tag}>, not <fmiModelDescription>")
    version = root.get("fmiVersion")
    if version is None:
        raise fail("no fmiVersion attribute")
    if version != "2.0":
        family = "FMI 1.0" if version.startswith("1.") else \
            "FMI 3.0" if version.startswith("3.") else f"FMI version {version!r}"
        raise fail(f"{family} FMU (fmiVersion={version!r}); only FMI 2.0 is supported")
    cs = root.find("CoSimulation")
    if cs is None:
        kind = "Model-Exchange-only FMU" if root.find("ModelExchange") is not None \
            else "neither CoSimulation nor ModelExchange declared"
        raise fail(f"{kind}; a Co-Simulation FMU is required")
    identifier = cs.get("modelIdentifier") or ""
    if not _IDENTIFIER.match(identifier):
        raise fail(f"CoSimulation modelIdentifier {identifier!r} is not a plain identifier")
    binary = binary_entry_name(identifier)
    if binary not in names or _is_dir(zf.getinfo(binary)):
        present = sorted({n.split("/")[1] for n in names
                          if n.startswith("binaries/") and n.count("/") >= 2})
        raise fail(f"no binary for this platform ({fmpy.platform}); "
                   f"platforms present: {present or 'none'}", binary)
    return identifier


def _check_dest(dest: Path) -> None:
    """``dest`` must be an existing, empty, real directory that others cannot write."""
    def fail(problem: str) -> FMUArchiveError:
        return FMUArchiveError(dest, [(None, f"extraction directory {problem}")])

    try:
        st = os.lstat(dest)
    except OSError as exc:
        raise fail(f"is not accessible: {exc.strerror}") from None
    if stat.S_ISLNK(st.st_mode) or not stat.S_ISDIR(st.st_mode):
        raise fail("is not a directory (or is a symlink)")
    if st.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise fail(f"is writable by others (mode {oct(st.st_mode & 0o777)}); "
                   "create it with tempfile.mkdtemp()")
    if os.listdir(dest):
        raise fail("is not empty")


def _write_entry(zf: zipfile.ZipFile, info: zipfile.ZipInfo, root_fd: int) -> None:
    """Create one entry below ``root_fd`` without following any link or overwriting."""
    parts = info.filename.rstrip("/").split("/")
    if any(part in ("", ".", "..") or "\0" in part for part in parts):  # second line of defence
        raise ValueError("unsafe path component")
    dir_names = parts if _is_dir(info) else parts[:-1]
    fds: list[int] = []
    fd = root_fd
    flags = os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC
    try:
        for part in dir_names:
            try:
                os.mkdir(part, 0o700, dir_fd=fd)
            except FileExistsError:
                pass
            fd = os.open(part, flags, dir_fd=fd)
            fds.append(fd)
        if _is_dir(info):
            return
        out = os.open(parts[-1], os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW
                      | os.O_CLOEXEC, 0o600, dir_fd=fd)
        with os.fdopen(out, "wb") as sink, zf.open(info) as source:
            left = info.file_size
            while chunk := source.read(min(_CHUNK, left + 1)):
                left -= len(chunk)
                if left < 0:
                    raise zipfile.BadZipFile("more data than its declared size")
                sink.write(chunk)
    finally:
        for opened in reversed(fds):
            os.close(opened)


def _verify_tree(path: str, dest: Path, infos: list[zipfile.ZipInfo]) -> None:
    """Check that ``dest`` holds exactly the archive's files and directories, all inside it."""
    root = os.path.realpath(dest)
    want_files = {info.filename for info in infos if not _is_dir(info)}
    got_files: set[str] = set()
    for current, dirs, files in os.walk(root, followlinks=False):
        for name in dirs + files:
            full = os.path.join(current, name)
            rel = os.path.relpath(full, root).replace(os.sep, "/")
            st = os.lstat(full)
            if stat.S_ISLNK(st.st_mode) or os.path.commonpath([root, os.path.realpath(full)]) \
                    != root:
                problem = "extracted path is a link or outside the extraction directory"
                raise FMUArchiveError(path, [(rel, problem)])
            if stat.S_ISREG(st.st_mode):
                got_files.add(rel)
    if got_files != want_files:
        odd = sorted(got_files ^ want_files)
        raise FMUArchiveError(path, [(name, "extracted tree differs from the archive")
                                     for name in odd])


def extract_fmu(fmu_path: str | os.PathLike[str], dest: Path, *,
                limits: ArchiveLimits = DEFAULT_LIMITS) -> ModelDescription:
    """Check an untrusted FMU archive, extract it into ``dest`` and return its description.

    Parameters
    ----------
    fmu_path : str or os.PathLike
        The ``.fmu`` file (a zip archive).
    dest : pathlib.Path
        Existing, empty directory not writable by group/others (``tempfile.mkdtemp()``);
        the caller owns it and removes it afterwards. On failure it is left empty.
    limits : ArchiveLimits, optional
        Zip-bomb thresholds (default: the module constants).

    Returns
    -------
    fmpy.model_description.ModelDescription
        ``fmpy.read_model_description(dest)`` of the extracted FMU.

    Raises
    ------
    FMUArchiveError
        The archive is unsafe (see the module docstring) or not an FMI 2.0 Co-Simulation FMU
        with a binary for this platform; raised before anything is written, except for data
        errors (bad CRC, truncated stream) found while unpacking.
    """
    path = os.fspath(fmu_path)
    dest = Path(dest)
    try:
        size = os.stat(path).st_size
    except OSError as exc:
        raise FMUArchiveError(path, [(None, f"cannot open: {exc.strerror or exc}")]) from None
    if not os.path.isfile(path):
        raise FMUArchiveError(path, [(None, "not a regular file")])
    try:
        zf = zipfile.ZipFile(path, "r")
    except _READ_ERRORS as exc:
        raise FMUArchiveError(path, [(None, f"not a zip archive (an FMU is one): {exc}")]) \
            from None
    with zf:
        infos = zf.infolist()
        _check_entries(path, infos, size, limits)
        try:
            _check_model_description(path, zf, {info.filename for info in infos})
        except _READ_ERRORS as exc:
            if isinstance(exc, FMUArchiveError):
                raise
            raise FMUArchiveError(path, [(_XML, f"unreadable: {exc}")]) from None
        _check_dest(dest)
        root_fd = os.open(dest, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
        current: zipfile.ZipInfo | None = None
        try:
            for current in infos:
                _write_entry(zf, current, root_fd)
        except _READ_ERRORS as exc:
            _empty(dest)
            entry = current.filename if current is not None else None
            raise FMUArchiveError(path, [(entry, f"cannot unpack: {exc}")]) from None
        finally:
            os.close(root_fd)
    try:
        _verify_tree(path, dest, infos)
        return fmpy.read_model_description(dest)
    except FMUArchiveError:
        _empty(dest)
        raise
    except Exception as exc:  # noqa: BLE001 - fmpy raises bare Exception, ValidationError …
        _empty(dest)
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise FMUArchiveError(path, [(_XML, f"rejected by fmpy: {first}")]) from None


def extract_archive(archive_path: str | os.PathLike[str], dest: Path, *,
                    limits: ArchiveLimits = DEFAULT_LIMITS) -> None:
    """Check any untrusted zip archive (e.g. an SSP) entry by entry and extract it into ``dest``.

    The same entry checks, extraction and tree verification as :func:`extract_fmu` (steps
    1, 3 and 4 of the module docstring), without the model-description checks.

    Raises
    ------
    FMUArchiveError
        The archive is unsafe or not a zip archive (``dest`` is left empty).
    """
    path = os.fspath(archive_path)
    dest = Path(dest)
    try:
        size = os.stat(path).st_size
    except OSError as exc:
        raise FMUArchiveError(path, [(None, f"cannot open: {exc.strerror or exc}")]) from None
    if not os.path.isfile(path):
        raise FMUArchiveError(path, [(None, "not a regular file")])
    try:
        zf = zipfile.ZipFile(path, "r")
    except _READ_ERRORS as exc:
        raise FMUArchiveError(path, [(None, f"not a zip archive: {exc}")]) from None
    with zf:
        infos = zf.infolist()
        _check_entries(path, infos, size, limits)
        _check_dest(dest)
        root_fd = os.open(dest, os.O_RDONLY | os.O_DIRECTORY | os.O_NOFOLLOW | os.O_CLOEXEC)
        current: zipfile.ZipInfo | None = None
        try:
            for current in infos:
                _write_entry(zf, current, root_fd)
        except _READ_ERRORS as exc:
            _empty(dest)
            entry = current.filename if current is not None else None
            raise FMUArchiveError(path, [(entry, f"cannot unpack: {exc}")]) from None
        finally:
            os.close(root_fd)
    try:
        _verify_tree(path, dest, infos)
    except FMUArchiveError:
        _empty(dest)
        raise


def _empty(dest: Path) -> None:
    """Remove everything inside ``dest`` (not ``dest`` itself), never following links."""
    for child in os.listdir(dest):
        full = os.path.join(dest, child)
        if os.path.isdir(full) and not os.path.islink(full):
            shutil.rmtree(full)
        else:
            os.unlink(full)

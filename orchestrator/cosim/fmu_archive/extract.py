"""Extraction of a checked archive into an empty private directory, and its verification.

Entries are created through directory descriptors with ``O_NOFOLLOW | O_EXCL``, each
streamed up to its declared size; afterwards the tree must hold exactly the archive's
files, none a link, all inside the destination.
"""

from __future__ import annotations

import lzma
import os
import shutil
import stat
import struct
import zipfile
import zlib
from pathlib import Path

import fmpy
from fmpy.model_description import ModelDescription

from orchestrator.cosim.fmu_archive.entries import (
    DEFAULT_LIMITS,
    ArchiveLimits,
    check_entries,
    is_dir,
)
from orchestrator.cosim.fmu_archive.errors import FMUArchiveError
from orchestrator.cosim.fmu_archive.model_description import (
    MODEL_DESCRIPTION,
    check_model_description,
)

__all__ = ["check_fmu", "extract_archive", "extract_fmu"]

_CHUNK = 1024**2  # [byte] copy buffer
_READ_ERRORS = (  # what zipfile and its decompressors raise on a corrupt archive
    zipfile.BadZipFile, zlib.error, lzma.LZMAError, struct.error, OSError, EOFError,
    ValueError, LookupError, NotImplementedError, RuntimeError)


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
    dir_names = parts if is_dir(info) else parts[:-1]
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
        if is_dir(info):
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
    want_files = {info.filename for info in infos if not is_dir(info)}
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
        The archive is unsafe (see the module docstring) or not an FMI 2.0 or 3.0 Co-Simulation FMU
        with a binary for this platform; raised before anything is written, except for data
        errors (bad CRC, truncated stream) found while unpacking.
    """
    path = os.fspath(fmu_path)
    dest = Path(dest)

    def check_inside(zf: zipfile.ZipFile, infos: list[zipfile.ZipInfo]) -> None:
        _checked_description(path, zf, infos)

    _unpack(path, dest, limits, "an FMU is one", check_inside)
    try:
        return fmpy.read_model_description(dest)
    except Exception as exc:  # noqa: BLE001 - fmpy raises bare Exception, ValidationError …
        _empty(dest)
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise FMUArchiveError(path, [(MODEL_DESCRIPTION, f"rejected by fmpy: {first}")]) from None


def check_fmu(fmu_path: str | os.PathLike[str], *,
              limits: ArchiveLimits = DEFAULT_LIMITS) -> str:
    """The checks :func:`extract_fmu` makes before writing anything (every entry, and
    ``modelDescription.xml`` inside the archive), without extracting; returns the
    Co-Simulation ``modelIdentifier``.

    Raises
    ------
    FMUArchiveError
        As :func:`extract_fmu`, except for what only unpacking finds (data errors) and
        fmpy's own reading of the description (:func:`extract_fmu` still makes both).
    """
    path = os.fspath(fmu_path)
    identifier = ""

    def check_inside(zf: zipfile.ZipFile, infos: list[zipfile.ZipInfo]) -> None:
        nonlocal identifier
        identifier = _checked_description(path, zf, infos)

    _open_checked(path, limits, "an FMU is one", check_inside)
    return identifier


def _checked_description(path: str, zf: zipfile.ZipFile, infos: list[zipfile.ZipInfo]) -> str:
    """:func:`check_model_description`, a read error as an :class:`FMUArchiveError`."""
    try:
        return check_model_description(path, zf, {info.filename for info in infos})
    except _READ_ERRORS as exc:
        if isinstance(exc, FMUArchiveError):
            raise
        raise FMUArchiveError(path, [(MODEL_DESCRIPTION, f"unreadable: {exc}")]) from None


def extract_archive(archive_path: str | os.PathLike[str], dest: Path, *,
                    limits: ArchiveLimits = DEFAULT_LIMITS) -> None:
    """Check any untrusted zip archive (e.g. an SSP) entry by entry and extract it into
    ``dest``: the entry checks, extraction and tree verification of :func:`extract_fmu`,
    without the model-description checks.

    Raises
    ------
    FMUArchiveError
        The archive is unsafe or not a zip archive (``dest`` is left empty).
    """
    _unpack(os.fspath(archive_path), Path(dest), limits, "", None)


def _open_checked(path: str, limits: ArchiveLimits, hint: str, check_inside
                  ) -> tuple[zipfile.ZipFile, list[zipfile.ZipInfo]]:
    """Open the zip archive ``path`` and check every entry (and, with
    ``check_inside(zf, infos)``, what it holds); the caller closes the archive."""
    try:
        size = os.stat(path).st_size
    except OSError as exc:
        raise FMUArchiveError(path, [(None, f"cannot open: {exc.strerror or exc}")]) from None
    if not os.path.isfile(path):
        raise FMUArchiveError(path, [(None, "not a regular file")])
    try:
        zf = zipfile.ZipFile(path, "r")
    except _READ_ERRORS as exc:
        why = f" ({hint})" if hint else ""
        raise FMUArchiveError(path, [(None, f"not a zip archive{why}: {exc}")]) from None
    try:
        infos = zf.infolist()
        check_entries(path, infos, size, limits)
        if check_inside is not None:
            check_inside(zf, infos)
    except BaseException:
        zf.close()
        raise
    return zf, infos


def _unpack(path: str, dest: Path, limits: ArchiveLimits, hint: str, check_inside) -> None:
    """Open ``path``, check every entry (and, with ``check_inside(zf, infos)``, what the
    archive holds) before anything is written, extract into ``dest`` without following
    links, and verify the written tree; ``dest`` is left empty on any failure."""
    zf, infos = _open_checked(path, limits, hint, check_inside)
    with zf:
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

"""Checks of an archive's entries, all made before anything is written.

Absolute paths, drive letters, ``..``/``.``/empty components, backslashes, control
characters, symlinks and special files, duplicates, files used as directories, encryption,
unsupported compression, overlapping data, and the zip-bomb limits (entry count, declared
size, compression ratio) of :class:`ArchiveLimits`.
"""

from __future__ import annotations

import re
import stat
import zipfile
from dataclasses import dataclass
from pathlib import PurePosixPath

from orchestrator.cosim.fmu_archive.errors import FMUArchiveError

__all__ = [
    "DEFAULT_LIMITS",
    "MAX_COMPRESSION_RATIO",
    "MAX_ENTRIES",
    "MAX_TOTAL_SIZE",
    "RATIO_CHECK_MIN_SIZE",
    "ArchiveLimits",
    "check_entries",
    "is_dir",
]

MAX_TOTAL_SIZE: int = 2 * 1024**3
"""Largest total declared unpacked size of all entries [byte] (2 GiB)."""
MAX_ENTRIES: int = 100_000
"""Largest number of entries (files and directories) in an archive."""
MAX_COMPRESSION_RATIO: float = 200.0
"""Largest unpacked/packed size ratio of one entry (deflate peaks at ~1030 on zeros)."""
RATIO_CHECK_MIN_SIZE: int = 1024**2
"""Entries smaller than this unpacked size [byte] (1 MiB) are exempt from the ratio guard."""

_LOCAL_HEADER_MIN = 30  # [byte] fixed part of a zip local file header
_SUPPORTED_COMPRESSION = frozenset(
    {zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED, zipfile.ZIP_BZIP2, zipfile.ZIP_LZMA})
_CONTROL = re.compile(r"[\x00-\x1f\x7f]")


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


def is_dir(info: zipfile.ZipInfo) -> bool:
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
    if kind == stat.S_IFDIR and not is_dir(info):
        problems.append("directory mode on a file name (no trailing '/')")
    if info.flag_bits & 0x1:
        problems.append("encrypted entry")
    if info.compress_type not in _SUPPORTED_COMPRESSION:
        problems.append(f"unsupported compression method {info.compress_type}")
    if info.compress_type == zipfile.ZIP_STORED and info.file_size != info.compress_size:
        problems.append(f"stored entry declares {info.file_size} bytes but holds "
                        f"{info.compress_size}")
    if is_dir(info) and info.file_size:
        problems.append(f"directory entry with {info.file_size} bytes of data")
    ratio = info.file_size / max(info.compress_size, 1)
    if info.file_size >= limits.ratio_check_min_size and ratio > limits.max_compression_ratio:
        problems.append(f"compression ratio {ratio:.0f} > {limits.max_compression_ratio:g} "
                        f"(declared {info.file_size} bytes from {info.compress_size}; zip bomb?)")
    return problems


def check_entries(path: str, infos: list[zipfile.ZipInfo], archive_size: int,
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
        if not is_dir(info):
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

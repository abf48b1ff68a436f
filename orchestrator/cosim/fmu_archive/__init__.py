"""Safe extraction and validation of untrusted FMU archives (FMI 2.0 and 3.0 Co-Simulation).

``zipfile.extractall`` (which ``fmpy.extract`` uses) trusts an archive's entry names, types
and sizes. :func:`extract_fmu` instead (1) checks every entry **before writing anything**
(absolute paths, drive letters, ``..``/``.``/empty components, backslashes, control
characters, symlinks and special files, duplicates, files used as directories,
encryption, overlapping data, entry count, declared size, compression ratio); (2) checks
``modelDescription.xml`` inside the archive (bounded size, hardened parser, no DOCTYPE,
FMI 2.0 or 3.0, ``CoSimulation``, plain ``modelIdentifier``, a binary for this platform);
(3) extracts into an empty private ``dest`` through directory descriptors with
``O_NOFOLLOW | O_EXCL``, streaming each entry up to its declared size; (4) verifies that
exactly the archive's files, none a link, were written inside ``dest``; (5) returns
``fmpy.read_model_description(dest)``. Every failure is an :class:`FMUArchiveError`
(``ValueError``) whose one-line message names the archive and the entry.

None of this makes an FMU safe to *run*: loading it executes its native code (and, for
pythonfmu FMUs, its Python) in this process.
"""

from orchestrator.cosim.fmu_archive.entries import (
    DEFAULT_LIMITS,
    MAX_COMPRESSION_RATIO,
    MAX_ENTRIES,
    MAX_TOTAL_SIZE,
    RATIO_CHECK_MIN_SIZE,
    ArchiveLimits,
)
from orchestrator.cosim.fmu_archive.errors import FMUArchiveError
from orchestrator.cosim.fmu_archive.extract import check_fmu, extract_archive, extract_fmu
from orchestrator.cosim.fmu_archive.model_description import (
    MAX_MODEL_DESCRIPTION_SIZE,
    binary_entry_name,
)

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
    "check_fmu",
    "extract_archive",
    "extract_fmu",
]

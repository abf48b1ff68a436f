"""Checks of ``modelDescription.xml`` read from inside the archive, before extraction.

Bounded size, a hardened parser, no DOCTYPE, FMI 2.0 or 3.0, ``CoSimulation`` with a plain
``modelIdentifier``, and a binary for this platform (FMI 2: ``binaries/linux64/``, FMI 3:
``binaries/x86_64-linux/``).
"""

from __future__ import annotations

import re
import zipfile

import fmpy
from lxml import etree

from orchestrator.cosim.fmu_archive.entries import is_dir
from orchestrator.cosim.fmu_archive.errors import FMUArchiveError

__all__ = ["MAX_MODEL_DESCRIPTION_SIZE", "MODEL_DESCRIPTION", "binary_entry_name",
           "check_model_description"]

MAX_MODEL_DESCRIPTION_SIZE: int = 64 * 1024**2
"""Largest ``modelDescription.xml`` [byte] (64 MiB) read into memory for validation."""
MODEL_DESCRIPTION = "modelDescription.xml"
"""Its name at the top of the archive."""
_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def binary_entry_name(model_identifier: str, fmi_version: str = "2.0") -> str:
    """Archive path of the shared library this platform loads, e.g. ``binaries/linux64/X.so``
    (FMI 2) or ``binaries/x86_64-linux/X.so`` (FMI 3)."""
    platform = fmpy.platform_tuple if fmi_version.startswith("3") else fmpy.platform
    return f"binaries/{platform}/{model_identifier}{fmpy.sharedLibraryExtension}"


def check_model_description(path: str, zf: zipfile.ZipFile, names: set[str]) -> str:
    """Validate ``modelDescription.xml`` inside the archive; return the model identifier."""
    def fail(problem: str, entry: str | None = MODEL_DESCRIPTION) -> FMUArchiveError:
        return FMUArchiveError(path, [(entry, problem)])

    if MODEL_DESCRIPTION not in names:
        raise fail("missing: an FMU has modelDescription.xml at the top level", None)
    info = zf.getinfo(MODEL_DESCRIPTION)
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
    if version != "2.0" and not version.startswith("3.0"):
        family = "FMI 1.0" if version.startswith("1.") else f"FMI version {version!r}"
        raise fail(f"{family} FMU (fmiVersion={version!r}); only FMI 2.0 and 3.0 are "
                   "supported")
    cs = root.find("CoSimulation")
    if cs is None:
        kind = "Model-Exchange-only FMU" if root.find("ModelExchange") is not None \
            else "neither CoSimulation nor ModelExchange declared"
        raise fail(f"{kind}; a Co-Simulation FMU is required")
    identifier = cs.get("modelIdentifier") or ""
    if not _IDENTIFIER.match(identifier):
        raise fail(f"CoSimulation modelIdentifier {identifier!r} is not a plain identifier")
    binary = binary_entry_name(identifier, version)
    if binary not in names or is_dir(zf.getinfo(binary)):
        present = sorted({n.split("/")[1] for n in names
                          if n.startswith("binaries/") and n.count("/") >= 2})
        raise fail(f"no FMI {version} binary for this platform ({binary.split('/')[1]}); "
                   f"platforms present: {present or 'none'}", binary)
    return identifier

"""FMI 3 packaging: pythonfmu3's builder, then its modelDescription.xml completed.

pythonfmu3 (0.3.4) writes the variables with ``<Dimension>``\\ s and units by name, but no
``UnitDefinitions`` for them, ``Output``/``InitialUnknown`` elements without
``dependencies`` (read as "depends on everything") and, in ``to_xml``,
``canHandleVariableCommunicationStepSize`` copied from the last *common* option (the
builder's options overwrite it, so they are always passed here).
:func:`complete_model_description3` makes it match the FMI 2 FMU
(:mod:`fmukit.model_description`):

- ``UnitDefinitions`` from the FMU's unit table;
- every ``Output`` with ``dependencies=""`` (no direct feedthrough);
- every ``InitialUnknown`` depending on the parameters only.

:func:`build_with_pythonfmu3` runs the builder and rewrites the archive with the completed
modelDescription and the extra resources, atomically.
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from pathlib import Path

from fmukit.arrays import ArrayVariable
from fmukit.model_description import UNITS, repack, start_completion

__all__ = ["build_with_pythonfmu3", "complete_model_description3"]

_ORDER = ("ModelExchange", "CoSimulation", "ScheduledExecution", "UnitDefinitions",
          "TypeDefinitions", "LogCategories", "DefaultExperiment", "ModelVariables",
          "ModelStructure")


def complete_model_description3(xml: bytes, variables: Sequence[ArrayVariable],
                                units: Mapping[str, Mapping[str, int]] = UNITS) -> bytes:
    """Return ``xml`` (pythonfmu3's modelDescription) completed as described above.

    Parameters
    ----------
    xml : bytes
    variables : sequence of ArrayVariable
        The FMU's variables after ``time`` (:func:`fmukit.arrays.array_view`).
    units : mapping
        Unit name -> SI base-unit exponents; must cover every Float64's unit and ``s``.

    Raises
    ------
    ValueError
        The variables in ``xml`` do not match ``variables``, or a unit is not in ``units``.
    """
    root = start_completion(xml, {v.unit for v in variables if v.type == "Real"} | {"s"},
                            units, _ORDER)

    listed = list(root.find("ModelVariables"))  # type: ignore[arg-type]
    if [e.get("name") for e in listed[1:]] != [v.name for v in variables]:
        raise ValueError("modelDescription variables differ from the variable table")
    vr = {v.name: e.get("valueReference") for v, e in zip(variables, listed[1:])}
    params = " ".join(vr[v.name] for v in variables if v.causality == "parameter")
    structure = ET.SubElement(root, "ModelStructure")
    outputs = [v for v in variables if v.causality == "output"]
    for v in outputs:
        ET.SubElement(structure, "Output", {"valueReference": vr[v.name],
                                            "dependencies": ""})
    for v in outputs:
        attrib = {"valueReference": vr[v.name], "dependencies": params}
        if params:
            attrib["dependenciesKind"] = " ".join("dependent" for _ in params.split())
        ET.SubElement(structure, "InitialUnknown", attrib)
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def build_with_pythonfmu3(script: Path, work: Path, dest: Path,
                          project_files: Sequence[Path], *,
                          variables: Sequence[ArrayVariable],
                          units: Mapping[str, Mapping[str, int]] = UNITS,
                          variable_step: bool = True,
                          extra: Mapping[str, bytes] | None = None) -> Path:
    """Build an FMI 3 FMU with pythonfmu3's builder in ``work`` and write it into ``dest``
    with its ``modelDescription.xml`` completed (:func:`complete_model_description3`) and
    the ``extra`` entries added, atomically; returns the FMU's path. The parameters are
    those of :func:`fmukit.model_description.build_with_pythonfmu`."""
    from pythonfmu3.builder import FmuBuilder

    raw = Path(FmuBuilder.build_FMU(
        script, dest=work / "out", project_files=list(project_files),
        needsExecutionTool=True, canHandleVariableCommunicationStepSize=variable_step,
        canBeInstantiatedOnlyOncePerProcess=False, canGetAndSetFMUState=True,
        canSerializeFMUState=True))
    sys.modules.pop(script.stem, None)
    return repack(raw, dest, lambda xml: complete_model_description3(xml, variables, units),
                  extra)

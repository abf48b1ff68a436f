"""FMI 2 packaging: pythonfmu's builder, then its modelDescription.xml completed.

pythonfmu 0.7 writes no units and an Outputs list without ``dependencies`` (read as "depends
on everything": masters then see an algebraic loop plant ↔ controller) and no
InitialUnknowns. :func:`complete_model_description` adds

- ``UnitDefinitions`` and ``unit=`` on every Real (from the FMU's variable table);
- ``Outputs`` with ``dependencies=""``: every output is a function of the state reached at
  the end of the last step, so an input set at a communication point affects the outputs
  only after the next ``fmi2DoStep`` (no direct feedthrough);
- ``InitialUnknowns``: every output, depending on the parameters only (the initial posture,
  placement and model), not on the inputs;
- a ``DefaultExperiment`` (0 … 5 s, 1 ms) if missing.

:func:`build_with_pythonfmu` runs pythonfmu's builder and rewrites the archive with the
completed modelDescription and any extra resources (the source stamp of :mod:`fmukit.build`).
"""

from __future__ import annotations

import sys
import xml.etree.ElementTree as ET
import zipfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from fmukit.variables import Variable

__all__ = ["UNITS", "build_with_pythonfmu", "complete_model_description", "repack",
           "start_completion"]

UNITS: dict[str, dict[str, int]] = {
    "rad": {"rad": 1},
    "rad/s": {"rad": 1, "s": -1},
    "rad/s2": {"rad": 1, "s": -2},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "N": {"kg": 1, "m": 1, "s": -2},
    "N.m": {"kg": 1, "m": 2, "s": -2},
    "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
    "kg": {"kg": 1},
    "kg.m2": {"kg": 1, "m": 2},
    "s": {"s": 1},
    "1": {},
}
"""Units of rigid-body mechanics and their SI base-unit exponents (an FMU may add its own)."""

_ORDER = ("ModelExchange", "CoSimulation", "UnitDefinitions", "TypeDefinitions",
          "LogCategories", "DefaultExperiment", "VendorAnnotations", "ModelVariables",
          "ModelStructure")


def _insert_ordered(root: ET.Element, elem: ET.Element, order: Sequence[str] = _ORDER) -> None:
    rank = order.index(elem.tag)
    for i, child in enumerate(list(root)):
        if child.tag in order and order.index(child.tag) > rank:
            root.insert(i, elem)
            return
    root.append(elem)


def start_completion(xml: bytes, used: set[str | None],
                     units: Mapping[str, Mapping[str, int]], order: Sequence[str]) -> ET.Element:
    """The parsed ``xml`` without its ``UnitDefinitions`` and ``ModelStructure``, with
    ``UnitDefinitions`` from ``units`` inserted in the schema's element ``order`` (both
    FMI versions).

    Raises
    ------
    ValueError
        A unit in ``used`` is not in ``units``.
    """
    root = ET.fromstring(xml)
    for tag in ("UnitDefinitions", "ModelStructure"):
        for old in root.findall(tag):
            root.remove(old)
    missing = sorted(used - set(units), key=str)
    if missing:
        raise ValueError(f"units {missing} are not in the unit table")
    unit_defs = ET.Element("UnitDefinitions")
    for name, exps in units.items():
        u = ET.SubElement(unit_defs, "Unit", {"name": name})
        ET.SubElement(u, "BaseUnit", {k: str(v) for k, v in exps.items()})
    _insert_ordered(root, unit_defs, order)
    return root


def complete_model_description(xml: bytes, variables: Sequence[Variable],
                               units: Mapping[str, Mapping[str, int]] = UNITS) -> bytes:
    """Return ``xml`` (pythonfmu's modelDescription) completed as described above.

    Parameters
    ----------
    xml : bytes
    variables : sequence of Variable
        The FMU's variables, in value-reference order (a :class:`~fmukit.variables.VariableTable`).
    units : mapping
        Unit name -> SI base-unit exponents; must cover every Real's unit.

    Raises
    ------
    ValueError
        The variables in ``xml`` do not match ``variables``, or a unit is not in ``units``.
    """
    root = start_completion(xml, {v.unit for v in variables if v.type == "Real"}, units,
                            _ORDER)
    if root.find("DefaultExperiment") is None:
        _insert_ordered(root, ET.Element("DefaultExperiment", {
            "startTime": "0.0", "stopTime": "5.0", "stepSize": "0.001"}))

    scalars = root.find("ModelVariables").findall("ScalarVariable")  # type: ignore[union-attr]
    if [s.get("name") for s in scalars] != [v.name for v in variables]:
        raise ValueError("modelDescription variables differ from the variable table")
    outputs, params = [], []
    for i, (sv, v) in enumerate(zip(scalars, variables), start=1):
        if v.type == "Real":
            sv.find("Real").set("unit", v.unit)  # type: ignore[union-attr,arg-type]
        if v.causality == "output":
            outputs.append(i)
        elif v.causality == "parameter":
            params.append(i)
    structure = ET.SubElement(root, "ModelStructure")
    out_node = ET.SubElement(structure, "Outputs")
    init_node = ET.SubElement(structure, "InitialUnknowns")
    deps = " ".join(str(i) for i in params)
    kinds = " ".join("dependent" for _ in params)
    for i in outputs:
        ET.SubElement(out_node, "Unknown", {"index": str(i), "dependencies": ""})
        ET.SubElement(init_node, "Unknown", {"index": str(i), "dependencies": deps,
                                             "dependenciesKind": kinds})
    ET.indent(root)
    return ET.tostring(root, encoding="UTF-8", xml_declaration=True)


def build_with_pythonfmu(script: Path, work: Path, dest: Path, project_files: Sequence[Path], *,
                         variables: Sequence[Variable],
                         units: Mapping[str, Mapping[str, int]] = UNITS,
                         variable_step: bool = True,
                         extra: Mapping[str, bytes] | None = None) -> Path:
    """Build an FMU with pythonfmu's builder in ``work`` and write it into ``dest`` with its
    ``modelDescription.xml`` completed (:func:`complete_model_description`) and the
    ``extra`` entries added, atomically (a ``.part`` file renamed); returns the FMU's path.

    Parameters
    ----------
    script : pathlib.Path
        The slave module (its stem is the module name pythonfmu executes).
    work, dest : pathlib.Path
        Scratch directory of the build and the output directory.
    project_files : sequence of pathlib.Path
        Packages and files put into the FMU's ``resources/``.
    variables, units
        The FMU's variable table and unit table.
    variable_step : bool
        ``canHandleVariableCommunicationStepSize``.
    extra : mapping, optional
        Archive name -> content of further entries (``resources/fmukit_stamp.txt``).
    """
    from pythonfmu.builder import FmuBuilder

    raw = Path(FmuBuilder.build_FMU(
        script, dest=work / "out", project_files=list(project_files),
        needsExecutionTool=True, canHandleVariableCommunicationStepSize=variable_step,
        canInterpolateInputs=False, canBeInstantiatedOnlyOncePerProcess=False,
        canGetAndSetFMUstate=True, canSerializeFMUstate=True))
    sys.modules.pop(script.stem, None)
    return repack(raw, dest, lambda xml: complete_model_description(xml, variables, units),
                  extra)


def repack(raw: Path, dest: Path, complete: Callable[[bytes], bytes],
           extra: Mapping[str, bytes] | None = None) -> Path:
    """Write the FMU ``raw`` into the directory ``dest`` with ``complete`` applied to its
    ``modelDescription.xml`` and the ``extra`` entries added, atomically (a ``.part`` file
    renamed); returns the new FMU's path."""
    target = dest / raw.name
    tmp_target = dest / (raw.name + ".part")
    with zipfile.ZipFile(raw) as zin, zipfile.ZipFile(tmp_target, "w",
                                                      zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == "modelDescription.xml":
                data = complete(data)
            zout.writestr(info.filename, data)
        for name, data in (extra or {}).items():
            zout.writestr(name, data)
    tmp_target.replace(target)
    return target.resolve()

"""Write an SSP 1.0 archive: SystemStructure.ssd, the FMUs and one ``.ssv`` per component.

The SSD lists every input and output of each FMU as a connector (type and unit from the
FMU's model description), every connection, the units used, a parameter binding per
component to ``resources/<component>.ssv`` and the default experiment: ``startTime``,
``stopTime`` and the step size as an OSP ``FixedStepAlgorithm`` annotation (read by libcosim)
and an OMSimulator ``FixedStepMaster`` annotation on the system. Components appear in
stepping order.
"""

from __future__ import annotations

import os
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
from lxml import etree

from orchestrator.cosim.fmu_layout import layout
from orchestrator.cosim.ssp.ssd import NS, SSD_FILE, ParameterValue

__all__ = ["ComponentSpec", "ssd_document", "ssv_document", "write_ssp"]

_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class ComponentSpec:
    """A component to write: name, its FMU file and its parameter values by variable name."""

    name: str
    fmu: Path
    parameters: Mapping[str, ParameterValue] = field(default_factory=dict)


def _e(parent: etree._Element | None, prefix: str, tag: str,
       attrib: Mapping[str, str] | None = None) -> etree._Element:
    name = f"{{{NS[prefix]}}}{tag}"
    if parent is None:  # every namespace on the root: libcosim 0.10 reads an xmlns
        # attribute on osp:Algorithm as an unknown algorithm
        prefixes = ("ssd", "ssc", "ssv", "osp", "oms") if tag == "SystemStructureDescription" \
            else ("ssv",)
        return etree.Element(name, attrib=dict(attrib or {}),
                             nsmap={k: NS[k] for k in prefixes})
    return etree.SubElement(parent, name, attrib=dict(attrib or {}))


def _text(value: ParameterValue) -> tuple[str, str]:
    if isinstance(value, bool):
        return "Boolean", "true" if value else "false"
    if isinstance(value, int):
        return "Integer", str(value)
    if isinstance(value, float):
        return "Real", repr(float(value))
    return "String", str(value)


def ssv_document(name: str, values: Mapping[str, ParameterValue],
                 units: Mapping[str, str | None] | None = None) -> bytes:
    """An ``ssv:ParameterSet`` (SSP 1.0) of ``values``; Reals carry ``units[name]``."""
    root = _e(None, "ssv", "ParameterSet", {"version": "1.0", "name": name})
    params = _e(root, "ssv", "Parameters")
    for k, v in values.items():
        p = _e(params, "ssv", "Parameter", {"name": k})
        kind, text = _text(v)
        attrib = {"value": text}
        unit = (units or {}).get(k)
        if kind == "Real" and unit:
            attrib["unit"] = unit
        _e(p, "ssv", kind, attrib)
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def ssd_document(name: str, components: Sequence[ComponentSpec],
                 connections: Sequence[tuple[str, str]], *, start_time: float,
                 stop_time: float, step: float) -> bytes:
    """The SystemStructure.ssd of the system (see the module docstring).

    Raises
    ------
    ValueError
        A connection names a component or variable that does not exist.
    """
    root = _e(None, "ssd", "SystemStructureDescription", {"version": "1.0", "name": name})
    system = _e(root, "ssd", "System", {"name": name})
    elements = _e(system, "ssd", "Elements")
    units: dict[str, dict[str, float]] = {}
    variables: dict[str, dict[str, object]] = {}
    for c in components:
        md = fmpy.read_model_description(str(c.fmu))
        for u in md.unitDefinitions:
            b = u.baseUnit
            units.setdefault(u.name, {} if b is None else {
                a: getattr(b, a) for a in (*_BASE, "factor", "offset")})
        comp = _e(elements, "ssd", "Component", {
            "name": c.name, "type": "application/x-fmu-sharedlibrary",
            "source": f"resources/{c.fmu.name}"})
        conns = _e(comp, "ssd", "Connectors")
        scalars = layout(md)[0]  # FMI 3 arrays as their elements q[1] …, types by family
        variables[c.name] = dict(scalars)
        for v in scalars.values():
            if v.causality not in ("input", "output"):
                continue
            k = _e(conns, "ssd", "Connector", {"name": v.name, "kind": v.causality})
            t = "Integer" if v.type == "Enumeration" else v.type
            _e(k, "ssc", t, {"unit": v.unit} if t == "Real" and v.unit else None)
        bindings = _e(comp, "ssd", "ParameterBindings")
        _e(bindings, "ssd", "ParameterBinding", {"source": f"resources/{c.name}.ssv"})
    conn_node = _e(system, "ssd", "Connections")
    for src, dst in connections:
        (se, _, sc), (ee, _, ec) = src.partition("."), dst.partition(".")
        for comp_name, var in ((se, sc), (ee, ec)):
            if var not in variables.get(comp_name, {}):
                raise ValueError(f"connection {src} -> {dst}: no variable {comp_name}.{var}")
        _e(conn_node, "ssd", "Connection", {"startElement": se, "startConnector": sc,
                                            "endElement": ee, "endConnector": ec})
    anns = _e(system, "ssd", "Annotations")
    ann = _e(anns, "ssc", "Annotation", {"type": "org.openmodelica"})
    oms = etree.SubElement(ann, f"{{{NS['oms']}}}Annotations")
    info = etree.SubElement(oms, f"{{{NS['oms']}}}SimulationInformation")
    etree.SubElement(info, f"{{{NS['oms']}}}FixedStepMaster",
                     {"description": "oms-ma", "stepSize": repr(float(step))})
    unit_node = _e(root, "ssd", "Units")
    for uname in sorted(units):
        u = _e(unit_node, "ssc", "Unit", {"name": uname})
        base = units[uname]
        attrib = {a: str(int(base[a])) for a in _BASE if base.get(a)}
        if base.get("factor", 1.0) != 1.0:
            attrib["factor"] = repr(float(base["factor"]))
        if base.get("offset", 0.0) != 0.0:
            attrib["offset"] = repr(float(base["offset"]))
        _e(u, "ssc", "BaseUnit", attrib)
    de = _e(root, "ssd", "DefaultExperiment", {"startTime": repr(float(start_time)),
                                               "stopTime": repr(float(stop_time))})
    de_anns = _e(de, "ssd", "Annotations")
    osp_ann = _e(de_anns, "ssc", "Annotation", {"type": "com.opensimulationplatform"})
    alg = etree.SubElement(osp_ann, f"{{{NS['osp']}}}Algorithm")
    etree.SubElement(alg, f"{{{NS['osp']}}}FixedStepAlgorithm",
                     {"baseStepSize": repr(float(step))})
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def write_ssp(out: str | os.PathLike[str], name: str, components: Sequence[ComponentSpec],
              connections: Sequence[tuple[str, str]], *, start_time: float, stop_time: float,
              step: float) -> Path:
    """Write the archive atomically (``out.part`` renamed) and return its path.

    Raises
    ------
    ValueError
        Two components share an FMU file name or a connection is wrong.
    OSError
        ``out`` cannot be written.
    """
    out = Path(out)
    files = [c.fmu.name for c in components]
    if len(set(files)) != len(files):
        raise ValueError(f"two components use FMU files of the same name: {files}")
    ssd = ssd_document(name, components, connections, start_time=start_time,
                       stop_time=stop_time, step=step)
    part = out.with_name(out.name + ".part")
    with zipfile.ZipFile(part, "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr(SSD_FILE, ssd)
        for c in components:
            md = fmpy.read_model_description(str(c.fmu))
            units = {v.name: v.unit for v in layout(md)[0].values()}
            zf.write(c.fmu, f"resources/{c.fmu.name}", compress_type=zipfile.ZIP_STORED)
            zf.writestr(f"resources/{c.name}.ssv",
                        ssv_document(f"{c.name} parameters", c.parameters, units))
    part.replace(out)
    return out

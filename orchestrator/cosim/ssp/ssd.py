"""Reading ``SystemStructure.ssd`` and ``.ssv`` files of SSP 1.0 (hardened lxml parser).

Supported subset: one top-level system of FMU components (``application/x-fmu-sharedlibrary``)
with their connectors, component-to-component connections (no linear or mapping
transformations), parameter bindings to ``.ssv`` files or inline parameter sets (component
level, or system level with ``prefix="component."``), and the ``DefaultExperiment``
(``startTime``, ``stopTime``, and the step size of an OSP ``FixedStepAlgorithm``
annotation or an OMSimulator ``FixedStepMaster`` annotation). Everything else that would
change the meaning of the system is reported as a problem.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from lxml import etree

__all__ = ["NS", "SSD_FILE", "ParameterValue", "SspComponent", "SspConnection",
           "SspDescription", "parse_ssd", "parse_ssv", "xml_parser"]

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations",
      "oms": "http://openmodelica.org/oms"}
"""XML namespaces by their conventional prefix (libcosim reads SSP 1.0 by these prefixes)."""

SSD_FILE = "SystemStructure.ssd"
"""The system description at the top of an SSP archive."""

FMU_TYPE = "application/x-fmu-sharedlibrary"
_MAX_XML = 64 * 1024**2  # [byte]

ParameterValue = float | int | bool | str
"""A parameter value as read from an ``.ssv`` (its SSP type decides the Python type)."""


def xml_parser() -> etree.XMLParser:
    """An lxml parser that resolves no entities, loads no DTD and touches no network."""
    return etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                           huge_tree=False, remove_comments=True)


def _q(prefix: str, tag: str) -> str:
    return f"{{{NS[prefix]}}}{tag}"


@dataclass
class SspComponent:
    """One FMU component: name, archive-relative source, connectors, bound parameters."""

    name: str
    source: str
    connectors: dict[str, str] = field(default_factory=dict)  # name -> kind
    parameters: dict[str, ParameterValue] = field(default_factory=dict)


@dataclass(frozen=True)
class SspConnection:
    """``start_element.start_connector -> end_element.end_connector``."""

    start_element: str
    start_connector: str
    end_element: str
    end_connector: str


@dataclass
class SspDescription:
    """What :func:`parse_ssd` found (``problems`` lists everything that is wrong)."""

    name: str = ""
    components: list[SspComponent] = field(default_factory=list)
    connections: list[SspConnection] = field(default_factory=list)
    start_time: float = 0.0
    stop_time: float | None = None
    step: float | None = None
    problems: list[str] = field(default_factory=list)


def _read_xml(path: Path, what: str, problems: list[str]) -> etree._Element | None:
    try:
        if path.stat().st_size > _MAX_XML:
            problems.append(f"{what}: larger than {_MAX_XML} bytes")
            return None
        root = etree.fromstring(path.read_bytes(), xml_parser())
    except OSError:
        problems.append(f"{what}: missing from the archive")
        return None
    except etree.XMLSyntaxError as exc:
        problems.append(f"{what}: not valid XML: {str(exc).splitlines()[0]}")
        return None
    info = root.getroottree().docinfo
    if info.internalDTD is not None or info.doctype:
        problems.append(f"{what}: DOCTYPE / entity declarations are not allowed")
        return None
    return root


def _value(elem: etree._Element) -> tuple[str, ParameterValue] | None:
    """(type, value) of the first typed child of an ``ssv:Parameter``."""
    for child in elem:
        tag = etree.QName(child).localname
        if etree.QName(child).namespace != NS["ssv"]:
            continue
        raw = child.get("value")
        if raw is None:
            return None
        if tag == "Real":
            return tag, float(raw)
        if tag == "Integer":
            return tag, int(raw)
        if tag == "Boolean":
            if raw not in ("true", "false", "1", "0"):
                raise ValueError(f"bad Boolean {raw!r}")
            return tag, raw in ("true", "1")
        if tag == "String":
            return tag, raw
        return None
    return None


def _parameter_set(root: etree._Element, what: str,
                   problems: list[str]) -> dict[str, ParameterValue]:
    if root.tag != _q("ssv", "ParameterSet"):
        problems.append(f"{what}: root element is not ssv:ParameterSet")
        return {}
    version = root.get("version", "")
    if not version.startswith("1."):
        problems.append(f"{what}: SSP parameter set version {version!r}; only SSP 1.0 is "
                        "supported")
        return {}
    out: dict[str, ParameterValue] = {}
    for p in root.iterfind("ssv:Parameters/ssv:Parameter", NS):
        name = p.get("name")
        try:
            got = _value(p)
        except ValueError as exc:
            problems.append(f"{what}: parameter {name!r}: {exc}")
            continue
        if name is None or got is None:
            problems.append(f"{what}: parameter {name!r} has no Real, Integer, Boolean or "
                            "String value")
            continue
        out[name] = got[1]
    return out


def parse_ssv(path: Path, what: str, problems: list[str]) -> dict[str, ParameterValue]:
    """Parameter values by name from an ``.ssv`` file (problems are appended)."""
    root = _read_xml(path, what, problems)
    return {} if root is None else _parameter_set(root, what, problems)


def _bindings(elem: etree._Element, base: Path, where: str,
              problems: list[str]) -> list[tuple[str, dict[str, ParameterValue]]]:
    """(prefix, values) of every ParameterBinding of ``elem``."""
    out = []
    for b in elem.iterfind("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        prefix = b.get("prefix", "")
        if b.get("type", "application/x-ssp-parameter-set") != \
                "application/x-ssp-parameter-set":
            problems.append(f"{where}: parameter binding of type {b.get('type')!r}; only "
                            "SSP parameter sets are supported")
            continue
        if b.find("ssd:ParameterMapping", NS) is not None:
            problems.append(f"{where}: parameter mappings are not supported")
        source = b.get("source")
        if source is not None:
            out.append((prefix, parse_ssv(_resolve(base, source, where, problems),
                                          f"{where}: parameter set {source!r}", problems)))
            continue
        inline = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
        if inline is None:
            problems.append(f"{where}: parameter binding without source or values")
            continue
        out.append((prefix, _parameter_set(inline, f"{where}: inline parameter set",
                                           problems)))
    return out


def _resolve(base: Path, source: str, where: str, problems: list[str]) -> Path:
    """An archive-relative URI as a path inside ``base`` (a problem if it leaves it)."""
    rel = source.removeprefix("./")
    if "://" in rel or rel.startswith("/") or ".." in Path(rel).parts:
        problems.append(f"{where}: source {source!r} is not a relative path inside the "
                        "archive")
        return base / "__invalid__"
    return base / rel


def _experiment(root: etree._Element, d: SspDescription) -> None:
    de = root.find("ssd:DefaultExperiment", NS)
    if de is None:
        return
    try:
        d.start_time = float(de.get("startTime", "0"))
        stop = de.get("stopTime")
        d.stop_time = None if stop is None else float(stop)
        step = de.find("ssd:Annotations/ssc:Annotation/osp:Algorithm/"
                       "osp:FixedStepAlgorithm", NS)
        if step is not None:
            d.step = float(step.get("baseStepSize", "nan"))
        oms = de.find(".//oms:FixedStepMaster", NS)
        if d.step is None and oms is not None and oms.get("stepSize") is not None:
            d.step = float(oms.get("stepSize"))  # type: ignore[arg-type]
    except ValueError as exc:
        d.problems.append(f"DefaultExperiment: {exc}")


def parse_ssd(root_dir: Path) -> SspDescription:
    """Read ``root_dir/SystemStructure.ssd`` (an extracted archive); never raises."""
    d = SspDescription()
    root = _read_xml(root_dir / SSD_FILE, SSD_FILE, d.problems)
    if root is None:
        return d
    if root.tag != _q("ssd", "SystemStructureDescription"):
        d.problems.append(f"{SSD_FILE}: root element is not ssd:SystemStructureDescription")
        return d
    version = root.get("version", "")
    if not version.startswith("1."):
        d.problems.append(f"SSP version {version!r} (SystemStructureDescription version); "
                          "only SSP 1.0 is supported")
        return d
    d.name = root.get("name", "")
    system = root.find("ssd:System", NS)
    if system is None:
        d.problems.append(f"{SSD_FILE}: no ssd:System")
        return d
    elements = system.find("ssd:Elements", NS)
    for elem in [] if elements is None else list(elements):
        tag = etree.QName(elem).localname
        name = elem.get("name", "")
        if tag != "Component":
            d.problems.append(f"element {name!r}: nested {tag} elements are not supported")
            continue
        if elem.get("type", FMU_TYPE) != FMU_TYPE:
            d.problems.append(f"component {name!r}: type {elem.get('type')!r} is not an FMU")
            continue
        comp = SspComponent(name=name, source=elem.get("source", ""))
        for c in elem.iterfind("ssd:Connectors/ssd:Connector", NS):
            comp.connectors[c.get("name", "")] = c.get("kind", "")
        for prefix, values in _bindings(elem, root_dir, f"component {name!r}", d.problems):
            comp.parameters.update({prefix + k: v for k, v in values.items()})
        d.components.append(comp)
    by_name = {c.name: c for c in d.components}
    for prefix, values in _bindings(system, root_dir, "system", d.problems):
        for k, v in values.items():
            full = prefix + k
            comp_name, dot, var = full.partition(".")
            if not dot or comp_name not in by_name:
                d.problems.append(f"system parameter {full!r} names no component")
                continue
            by_name[comp_name].parameters[var] = v
    for c in system.iterfind("ssd:Connections/ssd:Connection", NS):
        start, end = c.get("startElement"), c.get("endElement")
        if start is None or end is None:
            d.problems.append(f"connection {c.get('startConnector')!r} -> "
                              f"{c.get('endConnector')!r}: system connectors are not "
                              "supported (connect components directly)")
            continue
        if len(c):
            kinds = {etree.QName(t).localname for t in c}
            if kinds - {"Annotations", "ConnectionGeometry"}:
                d.problems.append(f"connection {start}.{c.get('startConnector')} -> {end}."
                                  f"{c.get('endConnector')}: transformations are not "
                                  "supported")
        d.connections.append(SspConnection(start, c.get("startConnector", ""), end,
                                           c.get("endConnector", "")))
    _experiment(root, d)
    return d

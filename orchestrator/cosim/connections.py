"""Connections ``"comp.var" -> "comp.var"`` and their check against the components.

A connection moves an output of one component to an input of another once per tick.
Types must match (Integer and Enumeration count as one), except that Integer and Boolean
outputs may feed Real inputs (0/1 for Booleans). All problems (unknown component or variable, wrong causality, mismatched or non-numeric type,
an input fed twice) are collected and raised together in one
:class:`~orchestrator.cosim.errors.ConnectionCheckError`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from orchestrator.cosim.component import Component
from orchestrator.cosim.errors import ConnectionCheckError
from orchestrator.cosim.variables import Variable

__all__ = [
    "Connection",
    "check_connections",
    "connected_inputs",
    "parse_connection",
    "resolve_variable",
    "split_name",
    "type_family",
]


@dataclass(frozen=True, kw_only=True)
class Connection:
    """One directed connection.

    Parameters
    ----------
    src, dst : str
        Qualified names ``component.variable`` of the source output and the target input.
    """

    src: str
    dst: str

    def __str__(self) -> str:
        return f"{self.src} -> {self.dst}"


def split_name(qualified: str) -> tuple[str, str]:
    """Split ``"comp.var"`` at the first dot into ``(comp, var)``.

    Variable names may contain dots (``body.x``); component names may not.

    Raises
    ------
    ValueError
        There is no dot, or one side is empty.
    """
    comp, dot, var = qualified.strip().partition(".")
    if not dot or not comp or not var:
        raise ValueError(f"{qualified!r} is not of the form 'component.variable'")
    return comp, var


def parse_connection(spec: str | tuple[str, str] | Connection) -> Connection:
    """Return a :class:`Connection` from ``"a.x -> b.u"``, ``("a.x", "b.u")`` or itself.

    Raises
    ------
    ValueError
        The text has no ``->`` or a side is not ``component.variable``.
    """
    if isinstance(spec, Connection):
        return spec
    if isinstance(spec, str):
        src, arrow, dst = spec.partition("->")
        if not arrow:
            raise ValueError(f"connection {spec!r} has no '->'")
    else:
        src, dst = spec
    src, dst = src.strip(), dst.strip()
    split_name(src)
    split_name(dst)
    return Connection(src=src, dst=dst)


def type_family(var_type: str) -> str:
    """Types that may be connected to each other share a family (Integer = Enumeration)."""
    return "Integer" if var_type == "Enumeration" else var_type


def connectable(src_type: str, dst_type: str) -> bool:
    """Same family, or a lossless widening of Integer/Boolean into Real."""
    return (type_family(src_type) == type_family(dst_type)
            or (dst_type == "Real" and src_type in ("Integer", "Enumeration", "Boolean")))


def resolve_variable(components: Mapping[str, Component], qualified: str,
                     problems: list[str]) -> Variable | None:
    """Look up ``comp.var``; on failure append a sentence to ``problems`` and return None."""
    try:
        comp_name, var_name = split_name(qualified)
    except ValueError as exc:
        problems.append(str(exc))
        return None
    comp = components.get(comp_name)
    if comp is None:
        problems.append(f"{qualified}: no component named {comp_name!r} "
                        f"(have {', '.join(sorted(components)) or 'none'})")
        return None
    var = comp.variables.get(var_name)
    if var is None:
        problems.append(f"{qualified}: component {comp_name!r} has no variable {var_name!r}")
        return None
    return var


def check_connections(components: Mapping[str, Component],
                      connections: Iterable[Connection]) -> list[Connection]:
    """Check every connection against the components' variables; raise all problems at once.

    Parameters
    ----------
    components : mapping of str to Component
        Components by name.
    connections : iterable of Connection

    Returns
    -------
    list of Connection
        The connections, unchanged, once all are valid.

    Raises
    ------
    ConnectionCheckError
        Listing every problem found.
    """
    problems: list[str] = []
    fed: dict[str, str] = {}
    checked: list[Connection] = []
    for c in connections:
        checked.append(c)
        src = resolve_variable(components, c.src, problems)
        dst = resolve_variable(components, c.dst, problems)
        if src is not None and src.causality != "output":
            problems.append(f"{c}: source {c.src} is a {src.causality}, not an output")
        if dst is not None and dst.causality != "input":
            problems.append(f"{c}: target {c.dst} is a {dst.causality}, not an input")
        for side, var in ((c.src, src), (c.dst, dst)):
            if var is not None and not var.numeric:
                problems.append(f"{c}: {side} is of type {var.type}, which cannot be connected")
        if (src is not None and dst is not None and src.numeric and dst.numeric
                and not connectable(src.type, dst.type)):
            problems.append(f"{c}: type mismatch {src.type} -> {dst.type}")
        if c.dst in fed:
            problems.append(f"{c.dst} is fed twice (from {fed[c.dst]} and {c.src})")
        fed.setdefault(c.dst, c.src)
    if problems:
        raise ConnectionCheckError(problems)
    return checked


def connected_inputs(connections: Sequence[Connection]) -> dict[str, str]:
    """Map each connected input ``comp.var`` to its source ``comp.var``."""
    return {c.dst: c.src for c in connections}

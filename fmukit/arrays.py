"""The array view of a variable table: what an FMI 3 FMU declares.

FMI 2 has scalars only, so an array is the structured names ``name[1]`` … ``name[n]``. FMI
3 declares ``name`` once with a ``<Dimension>``. :func:`array_view` groups the scalars of a
:class:`~fmukit.variables.VariableTable` into :class:`ArrayVariable`\\ s, generically:

- the elements of an array :class:`~fmukit.variables.Declaration` form one array;
- consecutive scalar declarations named ``base[1]`` … ``base[n]`` (same type, causality,
  unit and variability; the controller's inputs mirror the plant's outputs that way) form
  one array ``base`` too;
- every other scalar stays a scalar.

Names, units and types are the table's; an array's description is the elements' common
text with the varying part written as a range (``joint torque of joint 1…10 [N.m]``). The
order is the table's value-reference order, so an array's elements are the contiguous
scalar value references :attr:`ArrayVariable.vrs`. Nothing here depends on pythonfmu.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from fmukit.variables import Variable, VariableTable

__all__ = ["ArrayVariable", "array_view", "merged_description"]

_ELEMENT = re.compile(r"(.+)\[(\d+)\]\Z")


@dataclass(frozen=True)
class ArrayVariable:
    """One FMI 3 variable over the scalar variables ``vrs`` of a table.

    Attributes
    ----------
    name : str
        FMI 3 name (``tau``; a scalar keeps its table name).
    type, causality, unit, variability : str or None
        As in :class:`~fmukit.variables.Variable` (FMI 2 type names).
    description : str
        The scalar's description, or the elements' merged one (:func:`merged_description`).
    size : int or None
        Number of elements of an array; None for a scalar.
    vrs : range
        The table value references of the elements (one for a scalar).
    start : tuple
        The elements' start values (:attr:`~fmukit.variables.Variable.value`).
    """

    name: str
    type: str
    causality: str
    unit: str | None
    variability: str
    description: str
    size: int | None
    vrs: range
    start: tuple[object, ...]


def merged_description(texts: list[str]) -> str:
    """One description for array elements: the common prefix and suffix of ``texts`` with
    the part that varies written ``first…last`` (never cutting a word or number)."""
    if len(set(texts)) == 1:
        return texts[0]
    prefix = os.path.commonprefix(texts)
    suffix = os.path.commonprefix([t[len(prefix):][::-1] for t in texts])[::-1]
    while prefix and prefix[-1].isalnum():  # "joint 1" is not common to "joint 10"
        prefix = prefix[:-1]
    while suffix and suffix[0].isalnum():
        suffix = suffix[1:]
    first, last = (t[len(prefix):len(t) - len(suffix)] for t in (texts[0], texts[-1]))
    return f"{prefix}{first}…{last}{suffix}"


def _same_kind(a: Variable, b: Variable) -> bool:
    return (a.type, a.causality, a.unit, a.variability) == (b.type, b.causality, b.unit,
                                                            b.variability)


def _groups(table: VariableTable) -> list[tuple[str, list[Variable], bool]]:
    """``(name, elements, is_array)`` in value-reference order (see the module docstring)."""
    out: list[tuple[str, list[Variable], bool]] = []
    for v in table:
        m = _ELEMENT.match(v.name)
        if m is not None and out:
            base, k = m.group(1), int(m.group(2))
            name, elems, _ = out[-1]
            if name == base and k == len(elems) + 1 and _same_kind(elems[-1], v):
                elems.append(v)
                continue
        if m is not None and int(m.group(2)) == 1:
            out.append((m.group(1), [v], True))
        else:
            out.append((v.name, [v], False))
    return out


def array_view(table: VariableTable) -> tuple[ArrayVariable, ...]:
    """The FMI 3 variables of ``table``, in value-reference order (module docstring)."""
    out = []
    for name, elems, is_array in _groups(table):
        first = elems[0]
        out.append(ArrayVariable(
            name=name if is_array else first.name, type=first.type,
            causality=first.causality, unit=first.unit, variability=first.variability,
            description=merged_description([e.description for e in elems]),
            size=len(elems) if is_array else None,
            vrs=range(first.vr, elems[-1].vr + 1), start=tuple(e.value for e in elems)))
    return tuple(out)

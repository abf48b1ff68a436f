"""Where each scalar the master sees lives in an FMU, for FMI 2.0 and FMI 3.0 alike.

The master moves scalars named as in FMI 2 (``q[1]``, ``tau[3]``). An FMI 2 variable is one
such scalar. An FMI 3 array variable ``q`` of dimension 10 is the scalars ``q[1]`` …
``q[10]`` (row-major ``m[i,j]`` for more dimensions), all behind the one value reference of
``q``: reading ``q[3]`` means getting all of ``q`` and taking element 2. :func:`layout` maps
every scalar name to its :class:`Element` and its master
:class:`~orchestrator.cosim.variables.Variable` (FMI 3 types given by family: ``Float64`` and
``Float32`` are ``Real``, the integer types ``Integer``). :class:`Block` is one get/set call
over the variables of one type that a set of bound scalars needs.
"""

from __future__ import annotations

import ctypes
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.variables import Variable, parse_start

__all__ = ["FAMILY", "Block", "Element", "blocks", "layout"]

FAMILY: dict[str, str] = {
    "Float64": "Real", "Float32": "Real", "Int8": "Integer", "UInt8": "Integer",
    "Int16": "Integer", "UInt16": "Integer", "Int32": "Integer", "UInt32": "Integer",
    "Int64": "Integer", "UInt64": "Integer", "Enumeration": "Enumeration",
    "Boolean": "Boolean", "String": "String", "Binary": "Binary", "Clock": "Clock"}
"""The master's type (the FMI 2 family) of each FMI 3 type."""

_FN_TYPE2 = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer",
             "Boolean": "Boolean", "String": "String"}
_FN_TYPE3 = {**{t: t for t in FAMILY if t not in ("Enumeration", "Binary", "Clock")},
             "Enumeration": "Int64"}
_REAL_FN = ("Real", "Float64", "Float32")


@dataclass(frozen=True)
class Element:
    """Where one scalar lives: element ``offset`` of the variable ``vr`` of ``size`` values.

    Attributes
    ----------
    fn_type : str or None
        The type in the FMI function names (``Real``, ``Float64`` …); None when the master
        cannot move it (FMI 3 ``Binary``, ``Clock``).
    vr : int
        Value reference of the (array) variable.
    offset, size : int
        Position in the array and the array's number of values (0 and 1 for a scalar).
    """

    fn_type: str | None
    vr: int
    offset: int = 0
    size: int = 1


def _shape(v: Any) -> list[int]:
    out = []
    for d in v.dimensions:
        n = d.start if d.start is not None else getattr(d.variable, "start", None)
        out.append(int(n))
    return out


def layout(md: Any) -> tuple[dict[str, Variable], dict[str, Element]]:
    """Every scalar of the model description ``md`` (fmpy's) by name: its master variable
    and its element (see the module docstring)."""
    fmi3 = str(md.fmiVersion).startswith("3")
    variables: dict[str, Variable] = {}
    elements: dict[str, Element] = {}
    for v in md.modelVariables:
        kind = FAMILY.get(v.type, v.type) if fmi3 else v.type
        fn_type = (_FN_TYPE3 if fmi3 else _FN_TYPE2).get(v.type)
        shape = _shape(v) if fmi3 else []
        common = {"causality": v.causality, "type": kind, "value_reference": v.valueReference,
                  "variability": v.variability or "continuous",
                  "unit": getattr(v, "unit", None)}
        if not shape:
            variables[v.name] = Variable(name=v.name, start=parse_start(kind, v.start),
                                         **common)
            elements[v.name] = Element(fn_type, v.valueReference)
            continue
        size = int(np.prod(shape))
        starts: list[str | None] = (str(v.start).split() if v.start is not None
                                    else [None] * size)
        if len(starts) == 1 and size > 1:
            starts *= size
        for k, index in enumerate(itertools.product(*(range(1, n + 1) for n in shape))):
            name = f"{v.name}[{','.join(map(str, index))}]"
            start = starts[k] if k < len(starts) else None
            variables[name] = Variable(name=name, start=parse_start(kind, start), **common)
            elements[name] = Element(fn_type, v.valueReference, k, size)
    return variables, elements


class Block:
    """One get/set call moving the bound scalars of one FMI type.

    Parameters
    ----------
    client
        The FMI client (:class:`~orchestrator.cosim.fmi2.FMI2Instance` or
        :class:`~orchestrator.cosim.fmi3.FMI3Instance`): function prefix, ctypes types,
        whether calls carry the number of values.
    fn_type : str
        Type in the function names.
    elements : sequence of Element
        The bound scalars, in bind order.
    index : sequence of int
        Their positions in the component's ``u`` or ``y``.

    Attributes
    ----------
    view : ndarray
        The ctypes buffer as numpy: every value of the variables called, in value-reference
        order of first use.
    pos : ndarray of intp
        The bound scalars' positions in ``view``.
    whole : bool
        The bound scalars are ``view`` itself, in order (``u``/``y`` may then be ``view``).
    args : tuple
        The value references, their count, the buffer (and the number of values, FMI 3).
    """

    def __init__(self, client: Any, fn_type: str, elements: Sequence[Element],
                 index: Sequence[int]) -> None:
        base: dict[int, int] = {}
        n = 0
        for e in elements:
            if e.vr not in base:
                base[e.vr], n = n, n + e.size
        self.bases = base  # the first position of each variable in the buffer
        self.fn_type = fn_type
        self.real = fn_type in _REAL_FN
        self.n = n
        self.vr = (ctypes.c_uint * len(base))(*base)
        self.buf = (client.CTYPES[fn_type] * n)()
        self.view = np.ctypeslib.as_array(self.buf) if n else np.zeros(0)
        self.pos = np.array([base[e.vr] + e.offset for e in elements], dtype=np.intp)
        self.index = np.asarray(index, dtype=np.intp)
        self.whole = n == len(elements) and bool(np.array_equal(self.pos, np.arange(n)))
        self.args = (self.vr, len(base), self.buf) + ((n,) if client.N_VALUES else ())
        self.set_fn = f"{client.PREFIX}Set{fn_type}"
        self.get_fn = f"{client.PREFIX}Get{fn_type}"

    def put(self, u: np.ndarray) -> None:
        """Copy the bound values ``u[index]`` into the buffer, converted to its type."""
        values = u[self.index]
        self.view[self.pos] = values if self.real else np.rint(values).astype(np.int64)

    def take(self, y: np.ndarray) -> None:
        """Copy the bound values from the buffer into ``y[index]``."""
        y[self.index] = self.view[self.pos]


def blocks(client: Any, names: Sequence[str], variables: dict[str, Variable],
           elements: dict[str, Element], component: str) -> list[Block]:
    """One :class:`Block` per FMI type for the scalars ``names`` (in order).

    Raises
    ------
    ComponentError
        A scalar of a type the master cannot move (``String``, ``Binary`` …).
    """
    groups: dict[str, tuple[list[Element], list[int]]] = {}
    for i, n in enumerate(names):
        e = elements[n]
        if e.fn_type is None or e.fn_type == "String":
            raise ComponentError(component, f"variable {n!r} of type {variables[n].type} "
                                            "cannot be exchanged by the master")
        elems, idx = groups.setdefault(e.fn_type, ([], []))
        elems.append(e)
        idx.append(i)
    return [Block(client, t, elems, idx) for t, (elems, idx) in groups.items()]

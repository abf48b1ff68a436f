"""The variable table: each FMU variable declared once, value references derived from it.

An FMU lists :class:`Declaration`\\ s (a scalar, or an array ``name`` of ``size`` elements
that expands to the FMI structured names ``name[1]`` … ``name[size]``). The
:class:`VariableTable` expands them into scalar :class:`Variable`\\ s and numbers them: all
Reals first, then Booleans, Integers, Strings, each type in declaration order; the value
reference of a variable is its position. The slave registers its variables from the table
and takes every offset from it (:meth:`VariableTable.span`, :meth:`VariableTable.block`),
so no value reference is typed by hand. Nothing here depends on the FMI version.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

from fmukit.errors import DeclarationError

__all__ = ["CAUSALITIES", "TYPES", "Declaration", "Variable", "VariableTable", "indexed"]

TYPES: tuple[str, ...] = ("Real", "Boolean", "Integer", "String")
"""FMI scalar types, in value-reference order."""

CAUSALITIES: tuple[str, ...] = ("input", "output", "parameter")
"""Causalities the kit's slaves implement."""

_DEFAULTS: dict[str, object] = {"Real": 0.0, "Boolean": False, "Integer": 0, "String": ""}


def indexed(name: str, n: int) -> list[str]:
    """``[name[1], …, name[n]]`` (FMI structured naming, 1-based)."""
    return [f"{name}[{k}]" for k in range(1, n + 1)]


@dataclass(frozen=True)
class Variable:
    """One FMI scalar variable of a table.

    Attributes
    ----------
    name : str
        FMI name (``tau[3]``, ``body_mass`` …).
    type : str
        ``Real``, ``Boolean``, ``Integer`` or ``String``.
    causality : str
        ``output``, ``input`` or ``parameter``.
    unit : str or None
        Unit (Reals only; ``"1"`` for dimensionless).
    description : str
        Human-readable description with the unit.
    start : object
        Start value (inputs and parameters), None for outputs.
    variability : str
        ``fixed`` (parameters), ``continuous`` (other Reals) or ``discrete``.
    vr : int
        Value reference (position in the table).
    """

    name: str
    type: str
    causality: str
    unit: str | None
    description: str
    start: object = None
    variability: str = ""
    vr: int = -1

    @property
    def value(self) -> object:
        """Initial value held by a slave: the start value, or the type's zero."""
        return _DEFAULTS[self.type] if self.start is None else self.start


@dataclass(frozen=True)
class Declaration:
    """One declared variable, or an array of them.

    Attributes
    ----------
    name : str
        FMI name (scalar) or array name (``tau`` for ``tau[1]`` …).
    type, causality, unit
        As in :class:`Variable`.
    description : str or callable
        The description; for an array either one text for every element or a function of
        the 1-based element index.
    start : object or sequence
        Start value; for an array either one value for every element or one per element
        (a list or tuple of length ``size``).
    size : int or None
        None for a scalar; ``n >= 1`` for the array ``name[1]`` … ``name[n]``.
    variability : str or None
        None: ``fixed`` for parameters, ``continuous`` for other Reals, else ``discrete``.
    """

    name: str
    type: str
    causality: str
    unit: str | None = None
    description: str | Callable[[int], str] = ""
    start: object = None
    size: int | None = None
    variability: str | None = None

    def expand(self) -> list[Variable]:
        """The scalar variables of this declaration (value references not yet assigned).

        Raises
        ------
        DeclarationError
            Unknown type or causality, a bad size, or a start list of the wrong length.
        """
        if self.type not in TYPES:
            raise DeclarationError(self.name, f"unknown type {self.type!r}")
        if self.causality not in CAUSALITIES:
            raise DeclarationError(self.name, f"unknown causality {self.causality!r}")
        if self.type == "Real" and not self.unit:
            raise DeclarationError(self.name, "a Real needs a unit ('1' if dimensionless)")
        variability = self.variability or (
            "fixed" if self.causality == "parameter"
            else "continuous" if self.type == "Real" else "discrete")
        if self.size is None:
            desc = self.description(1) if callable(self.description) else self.description
            return [Variable(self.name, self.type, self.causality, self.unit, desc,
                             self.start, variability)]
        if self.size < 1:
            raise DeclarationError(self.name, f"array size {self.size} < 1")
        starts: Sequence[Any]
        if isinstance(self.start, (list, tuple)):
            if len(self.start) != self.size:
                raise DeclarationError(self.name, f"{len(self.start)} start values for "
                                                  f"{self.size} elements")
            starts = self.start
        else:
            starts = [self.start] * self.size
        return [Variable(name, self.type, self.causality, self.unit,
                         self.description(k) if callable(self.description)
                         else self.description, starts[k - 1], variability)
                for k, name in enumerate(indexed(self.name, self.size), start=1)]


class VariableTable:
    """The variables of one FMU in value-reference order (see the module docstring).

    Parameters
    ----------
    declarations : iterable of Declaration

    Raises
    ------
    DeclarationError
        A bad declaration or a name declared twice.
    """

    def __init__(self, declarations: Iterable[Declaration]) -> None:
        decls = tuple(declarations)
        expanded = [(d, v) for d in decls for v in d.expand()]
        expanded.sort(key=lambda dv: TYPES.index(dv[1].type))  # stable: declaration order
        self.variables: tuple[Variable, ...] = tuple(
            Variable(v.name, v.type, v.causality, v.unit, v.description, v.start,
                     v.variability, vr) for vr, (_, v) in enumerate(expanded))
        self._vr: dict[str, int] = {}
        for v in self.variables:
            if v.name in self._vr:
                raise DeclarationError(v.name, "declared twice")
            self._vr[v.name] = v.vr
        self._spans: dict[str, slice] = {}
        for d in decls:
            vrs = [self._vr[v.name] for v in d.expand()]
            if d.name in self._spans and d.size is not None:
                raise DeclarationError(d.name, "array declared twice")
            self._spans.setdefault(d.name, slice(vrs[0], vrs[-1] + 1))
        self._blocks = {t: range(next((v.vr for v in self.variables if v.type == t),
                                      len(self.variables)),
                                 sum(v.type in TYPES[:i + 1] for v in self.variables))
                        for i, t in enumerate(TYPES)}

    def __len__(self) -> int:
        return len(self.variables)

    def __iter__(self) -> Iterator[Variable]:
        return iter(self.variables)

    def __getitem__(self, vr: int) -> Variable:
        return self.variables[vr]

    def vr(self, name: str) -> int:
        """Value reference of the scalar variable ``name``; ``KeyError`` if unknown."""
        return self._vr[name]

    def by_name(self) -> dict[str, int]:
        """Value reference of every variable by name."""
        return dict(self._vr)

    def name(self, vr: int) -> str:
        """FMI name of value reference ``vr`` (``<vr N>`` if there is none)."""
        return self.variables[vr].name if 0 <= vr < len(self.variables) else f"<vr {vr}>"

    def span(self, name: str) -> slice:
        """Value references of the declaration ``name`` (an array's elements, or a scalar)."""
        return self._spans[name]

    def block(self, type: str) -> range:
        """Value references of all variables of one FMI type (contiguous)."""
        return self._blocks[type]

    def select(self, *, type: str | None = None,
               causality: str | None = None) -> list[int]:
        """Value references of the variables of ``type`` and ``causality`` (None: any)."""
        return [v.vr for v in self.variables
                if (type is None or v.type == type)
                and (causality is None or v.causality == causality)]

    def names(self, *, type: str | None = None,
              causality: str | None = None) -> tuple[str, ...]:
        """Names of the variables of ``type`` and ``causality``, in value-reference order."""
        return tuple(self.variables[vr].name for vr in self.select(type=type,
                                                                   causality=causality))

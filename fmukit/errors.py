"""Exceptions of the FMU-authoring kit; each carries the data that locates the problem.

:class:`DataError` is the base of every error here (and of the plant's): the constructor's
arguments are the error's data, its attributes and what pickling rebuilds it from.
"""

from __future__ import annotations

from typing import ClassVar

__all__ = ["DataError", "DeclarationError", "FixedParameterError", "NotSettableError",
           "StateError", "VariableTypeError"]


class DataError(Exception):
    """Base of the errors that carry their data.

    A subclass names its constructor's positional arguments in ``_fields`` (each becomes
    the attribute of that name) and its message in ``_template`` (``str.format`` of the
    fields) or, when that is not enough, in :meth:`_message`. Pickling rebuilds the error
    from the same arguments (Dask workers send errors back). Subclasses also subclass the
    builtin that fits (``ValueError`` …), which receives the message.
    """

    _fields: ClassVar[tuple[str, ...]] = ()
    _template: ClassVar[str] = ""

    def __init__(self, *args: object) -> None:
        if len(args) != len(self._fields):
            raise TypeError(f"{type(self).__name__} takes {len(self._fields)} arguments "
                            f"({', '.join(self._fields)}), got {len(args)}")
        for name, value in zip(self._fields, args):
            setattr(self, name, value)
        super().__init__(self._message())

    def _message(self) -> str:
        """The error's text: ``_template`` formatted with the fields."""
        return self._template.format(**{name: getattr(self, name) for name in self._fields})

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (type(self), tuple(getattr(self, name) for name in self._fields))


class DeclarationError(DataError, ValueError):
    """A variable table is declared wrongly (duplicate name, unknown type, bad start).

    Attributes
    ----------
    name : str
        The declared variable (or array) name.
    reason : str
        What is wrong with it.
    """

    name: str
    reason: str
    _fields = ("name", "reason")
    _template = "variable {name}: {reason}"


class VariableTypeError(DataError, TypeError):
    """A value reference passed to a get/set of one FMI type names no variable of that type.

    Attributes
    ----------
    vr : int
        The value reference.
    type : str
        The FMI type of the call (``Real``, ``Boolean``, ``Integer``, ``String``).
    """

    vr: int
    type: str
    _fields = ("vr", "type")
    _template = "value reference {vr} is not a {type} variable"


class NotSettableError(DataError, TypeError):
    """A set call names an output; ``name`` is the output's FMI name."""

    name: str
    _fields = ("name",)
    _template = "variable {name} is an output, not settable"


class FixedParameterError(DataError, ValueError):
    """A parameter (variability ``fixed``) is set after initialisation; ``name`` is its FMI
    name."""

    name: str
    _fields = ("name",)
    _template = "parameter {name} is fixed: it cannot change after initialisation"


class StateError(DataError, ValueError):
    """Serialised FMU state that is not this model's.

    Attributes
    ----------
    model : str
        The model name (``ExoPlant`` …).
    reason : str
        What is wrong with the data.
    """

    model: str
    reason: str
    _fields = ("model", "reason")
    _template = "serialized FMU state {reason}"

"""Exceptions of the FMU-authoring kit; each carries the data that locates the problem."""

from __future__ import annotations

from typing import ClassVar

__all__ = ["DeclarationError", "FixedParameterError", "NotSettableError", "StateError",
           "VariableTypeError"]


class DeclarationError(ValueError):
    """A variable table is declared wrongly (duplicate name, unknown type, bad start).

    Attributes
    ----------
    name : str
        The declared variable (or array) name.
    reason : str
        What is wrong with it.
    """

    def __init__(self, name: str, reason: str) -> None:
        self.name = name
        self.reason = reason
        super().__init__(f"variable {name}: {reason}")

    def __reduce__(self) -> tuple:  # picklable (Dask workers)
        return (type(self), (self.name, self.reason))


class VariableTypeError(TypeError):
    """A value reference passed to a get/set of one FMI type names no variable of that type.

    Attributes
    ----------
    vr : int
        The value reference.
    type : str
        The FMI type of the call (``Real``, ``Boolean``, ``Integer``, ``String``).
    """

    def __init__(self, vr: int, type: str) -> None:
        self.vr = vr
        self.type = type
        super().__init__(f"value reference {vr} is not a {type} variable")

    def __reduce__(self) -> tuple:
        return (type(self), (self.vr, self.type))


class _VariableError(Exception):
    """Base of the errors about one named variable: ``name`` and a message template."""

    _template: ClassVar[str]

    def __init__(self, name: str) -> None:
        self.name = name
        super().__init__(self._template.format(name=name))

    def __reduce__(self) -> tuple:
        return (type(self), (self.name,))


class NotSettableError(_VariableError, TypeError):
    """A set call names an output; ``name`` is the output's FMI name."""

    _template = "variable {name} is an output, not settable"


class FixedParameterError(_VariableError, ValueError):
    """A parameter (variability ``fixed``) is set after initialisation; ``name`` is its FMI
    name."""

    _template = "parameter {name} is fixed: it cannot change after initialisation"


class StateError(ValueError):
    """Serialised FMU state that is not this model's.

    Attributes
    ----------
    model : str
        The model name (``ExoPlant`` …).
    reason : str
        What is wrong with the data.
    """

    def __init__(self, model: str, reason: str) -> None:
        self.model = model
        self.reason = reason
        super().__init__(f"serialized FMU state {reason}")

    def __reduce__(self) -> tuple:
        return (type(self), (self.model, self.reason))

"""Variables of a co-simulation component, as the master sees them.

A component (FMU or in-process) exposes a mapping ``name -> Variable``. The master uses the
causality and type to check connections, and moves every value as ``float64`` (Integer and
Boolean values are exact in a double); the FMU adapter converts at the FMI boundary.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

__all__ = ["RECORD_DTYPE", "Causality", "VarType", "Variable", "parse_start"]

Causality = Literal["input", "output", "parameter", "calculatedParameter", "local",
                    "independent"]
VarType = Literal["Real", "Integer", "Boolean", "String", "Enumeration"]

RECORD_DTYPE: dict[str, np.dtype] = {
    "Real": np.dtype(np.float64),
    "Integer": np.dtype(np.int64),
    "Enumeration": np.dtype(np.int64),
    "Boolean": np.dtype(np.int8),
}
"""Column dtype of a recorded variable by FMI type (Booleans are stored as 0/1)."""


@dataclass(frozen=True, kw_only=True)
class Variable:
    """One scalar variable of a component.

    Parameters
    ----------
    name : str
        Variable name (``q[1]``, ``tau[3]`` …).
    causality : str
        FMI causality (``input``, ``output``, ``parameter`` …).
    type : str
        FMI type (``Real``, ``Integer``, ``Boolean``, ``String``, ``Enumeration``).
    value_reference : int
        FMI value reference; for in-process components the index in their arrays.
    start : float, int, bool, str or None
        Start value from the model description, if any (in the variable's unit).
    variability : str
        FMI variability (``continuous``, ``discrete``, ``fixed``, ``tunable``, ``constant``).
    unit : str or None
        Unit name, if declared.
    """

    name: str
    causality: str
    type: str
    value_reference: int
    start: float | int | bool | str | None = None
    variability: str = "continuous"
    unit: str | None = None

    @property
    def numeric(self) -> bool:
        """Whether the value can move through the master's ``float64`` buffers."""
        return self.type in RECORD_DTYPE


def parse_start(var_type: str, text: str | None) -> float | int | bool | str | None:
    """Convert a start value as written in a model description to a Python value.

    Parameters
    ----------
    var_type : str
        FMI type of the variable.
    text : str or None
        The ``start`` attribute (``"1.5"``, ``"true"``, ``"3"`` …).

    Returns
    -------
    float, int, bool, str or None
        The typed value; ``None`` when there is no start value.
    """
    if text is None:
        return None
    if var_type == "Real":
        return float(text)
    if var_type in ("Integer", "Enumeration"):
        return int(text)
    if var_type == "Boolean":
        return str(text).strip().lower() in ("true", "1")
    return str(text)

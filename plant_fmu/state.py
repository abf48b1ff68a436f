"""Full plant state for save/restore and FMU state serialisation (JSON-safe, exact)."""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["PlantState"]

_ARRAYS = ("positions", "velocities", "accelerations", "commands", "f_ext", "outputs")


@dataclass(frozen=True, kw_only=True, eq=False)
class PlantState:
    """Everything a continuation of :class:`~plant_fmu.plant.ExoPlant` depends on.

    Attributes
    ----------
    time : float
        Simulation time [s].
    positions, velocities, accelerations : (n_dof,) ndarray
        DART generalised coordinates [rad or m], their rates [rad/s or m/s] and
        accelerations [rad/s² or m/s²] (base DOF first for the floating base).
    commands : (n_dof,) ndarray
        Joint torques held [N·m] (DART order).
    f_ext : (3,) ndarray
        External pelvis force held [N].
    outputs : (119,) ndarray
        Cached real outputs (they depend on the last step's contacts).
    flags : (3,) ndarray of bool
        Cached ``contact_right``, ``contact_left``, ``fallen``.
    contact_sign : float
        Cached sign convention of DART's contact forces (0 when not yet known).
    actuators : dict or None
        The drive's delay line and torque, the sensors' last readings and noise generator
        (JSON-safe; :meth:`plant_fmu.plant.ExoPlant.save_state`); None for the ideal plant.
    """

    time: float
    positions: NDArray[np.float64]
    velocities: NDArray[np.float64]
    accelerations: NDArray[np.float64]
    commands: NDArray[np.float64]
    f_ext: NDArray[np.float64]
    outputs: NDArray[np.float64]
    flags: NDArray[np.bool_]
    contact_sign: float
    actuators: dict[str, Any] | None = None

    def to_bytes(self) -> bytes:
        """Serialise to UTF-8 JSON; floats are written with ``repr`` so they round-trip."""
        d: dict[str, object] = {k: getattr(self, k).tolist() for k in _ARRAYS}
        d["time"] = self.time
        d["flags"] = [bool(b) for b in self.flags]
        d["contact_sign"] = self.contact_sign
        if self.actuators is not None:
            d["actuators"] = self.actuators
        return json.dumps(d).encode("utf-8")

    @classmethod
    def from_bytes(cls, data: bytes) -> PlantState:
        """Inverse of :meth:`to_bytes`; raises ``ValueError`` on malformed data."""
        try:
            d = json.loads(bytes(data).decode("utf-8"))
            kw = {k: np.array(d[k], dtype=float) for k in _ARRAYS}
            return cls(time=float(d["time"]), flags=np.array(d["flags"], dtype=bool),
                       contact_sign=float(d["contact_sign"]),
                       actuators=d.get("actuators"), **kw)
        except (KeyError, TypeError, UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise ValueError(f"not a serialised plant state: {exc}") from exc

    def equals(self, other: PlantState) -> bool:
        """Bit-for-bit equality of every field."""
        return (self.time == other.time and self.contact_sign == other.contact_sign
                and all(np.array_equal(getattr(self, k), getattr(other, k)) for k in _ARRAYS)
                and np.array_equal(self.flags, other.flags)
                and json.dumps(self.actuators) == json.dumps(other.actuators))

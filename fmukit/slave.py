"""Slave logic shared by the kit's FMUs, independent of the FMI version and of pythonfmu.

:class:`SlaveLogic` holds one value store per FMI type, indexed by value reference (from the
class's :class:`~fmukit.variables.VariableTable` ``TABLE``): Reals in one float64 array, the
other types in lists. It builds the wrapped *model* (the plain class the FMU adapts) from
the parameters on demand — at the first output read in Initialization Mode or at the exit
of Initialization Mode — and enforces that parameters are fixed afterwards. Its FMU state is
one JSON envelope::

    {"values": {"Real": [...], "Boolean": [...], "Integer": [...], "String": [...]},
     "initialized": bool, "params_dirty": bool, <MODEL_STATE_KEY>: str or null}

A subclass provides :meth:`SlaveLogic._build_model`, :meth:`SlaveLogic._copy_outputs` and
the model state as text (:meth:`SlaveLogic._save_model`, :meth:`SlaveLogic._load_model`);
an FMI binding (:mod:`fmukit.fmi2`) maps the FMI calls onto the methods here.
"""

from __future__ import annotations

import json
from typing import Any, ClassVar

import numpy as np

from fmukit.errors import FixedParameterError, NotSettableError, StateError, VariableTypeError
from fmukit.variables import TYPES, VariableTable

__all__ = ["SlaveLogic"]

_CONVERT: dict[str, Any] = {"Real": float, "Boolean": bool, "Integer": int, "String": str}


class SlaveLogic:
    """Value store, parameter lifecycle and FMU-state envelope (see the module docstring).

    Class attributes
    ----------------
    TABLE : VariableTable
        The FMU's variables.
    MODEL_NAME : str
        FMI model name (used in messages).
    MODEL_STATE_KEY : str
        Key of the model's state in the FMU-state envelope.
    """

    TABLE: ClassVar[VariableTable]
    MODEL_NAME: ClassVar[str] = "model"
    MODEL_STATE_KEY: ClassVar[str] = "model"

    def _init_values(self) -> None:
        """Start values into the stores; no model yet (call from ``__init__``)."""
        tab = self.TABLE
        self._real = np.array([v.value for v in tab if v.type == "Real"], dtype=float)
        self._values: dict[str, Any] = {t: [v.value for v in tab if v.type == t]
                                        for t in TYPES[1:]}
        self._values["Real"] = self._real
        self._model: Any = None
        self._params_dirty = True
        self._inputs_dirty = True
        self._initialized = False
        outs = tab.select(type="Real", causality="output")
        self._real_outputs = outs
        self._real_out_slice = (slice(outs[0], outs[-1] + 1)
                                if outs and outs == list(range(outs[0], outs[-1] + 1))
                                else None)
        self._real_inputs = tab.select(type="Real", causality="input")
        ins = self._real_inputs
        self._real_in_slice = (slice(ins[0], ins[-1] + 1)
                               if ins and ins == list(range(ins[0], ins[-1] + 1)) else None)
        self._is_output = [v.causality == "output" for v in tab]

    # ------------------------------------------------------------------ to override
    def _build_model(self, parameters: dict[str, Any]) -> Any:
        """The wrapped model built from the parameter values by name."""
        raise NotImplementedError

    def _copy_outputs(self) -> None:
        """Copy the model's outputs into the value stores."""
        raise NotImplementedError

    def _save_model(self) -> str:
        """The model's state as text (JSON-safe)."""
        raise NotImplementedError

    def _load_model(self, text: str) -> None:
        """Inverse of :meth:`_save_model`."""
        raise NotImplementedError

    # ------------------------------------------------------------------ model lifecycle
    def parameters(self) -> dict[str, Any]:
        """Current value of every parameter by name (Python scalars)."""
        out = {}
        for v in self.TABLE:
            if v.causality == "parameter":
                store = self._values[v.type]
                k = v.vr - self.TABLE.block(v.type).start
                out[v.name] = float(store[k]) if v.type == "Real" else store[k]
        return out

    def _ensure_model(self) -> Any:
        """The model, (re)built from the parameters if there is none or they changed."""
        if self._model is None or self._params_dirty:
            self._model = None
            self._model = self._build_model(self.parameters())
            self._params_dirty = False
            self._inputs_dirty = True
            self._copy_outputs()
        return self._model

    def _enter_initialization(self) -> None:
        self._initialized = False

    def _exit_initialization(self) -> None:
        self._ensure_model()
        self._initialized = True

    # ------------------------------------------------------------------ values
    def _check_refs(self, type: str, vrs: list[int]) -> int:
        """Raise unless every ``vrs`` is a ``type`` variable; return the block's first VR."""
        block = self.TABLE.block(type)
        for vr in vrs:
            if vr not in block:
                raise VariableTypeError(vr, type)
        return block.start

    def _check_settable(self, vrs: list[int]) -> None:
        """Refuse outputs, and parameters after initialisation; mark parameters changed."""
        for vr in vrs:
            v = self.TABLE[vr]
            if v.causality == "output":
                raise NotSettableError(v.name)
            if v.causality == "parameter":
                if self._initialized:
                    raise FixedParameterError(v.name)
                self._params_dirty = True

    def get_values(self, type: str, vrs: list[int]) -> list[Any]:
        """Values of the ``type`` variables ``vrs`` (outputs in Initialization Mode build
        the model first)."""
        if type == "Real" and vrs == self._real_outputs and self._real_out_slice is not None:
            if not self._initialized and self._model is None:
                self._ensure_model()  # outputs asked for in Initialization Mode
            return self._real[self._real_out_slice].tolist()  # the common request
        first = self._check_refs(type, vrs)
        if not self._initialized and self._model is None and any(
                self._is_output[vr] for vr in vrs):
            self._ensure_model()
        if type == "Real":
            return self._real[vrs].tolist()
        store = self._values[type]
        return [store[vr - first] for vr in vrs]

    def set_values(self, type: str, vrs: list[int], values: list[Any]) -> None:
        """Set the ``type`` variables ``vrs`` (inputs any time, parameters until
        initialised)."""
        if type == "Real" and vrs == self._real_inputs and self._real_in_slice is not None:
            self._real[self._real_in_slice] = values  # the common request: all inputs
            self._inputs_dirty = True
            return
        if not vrs:
            return
        first = self._check_refs(type, vrs)
        self._check_settable(vrs)
        if type == "Real":
            self._real[vrs] = values
        else:
            store, conv = self._values[type], _CONVERT[type]
            for vr, x in zip(vrs, values):
                store[vr - first] = conv(x)
        self._inputs_dirty = True

    # ------------------------------------------------------------------ FMU state
    def state(self) -> dict[str, Any]:
        """The FMU state envelope (JSON-safe)."""
        model = self._model
        return {"values": {t: (v.tolist() if t == "Real" else list(v))
                           for t, v in self._values.items()},
                "initialized": self._initialized, "params_dirty": self._params_dirty,
                self.MODEL_STATE_KEY: None if model is None or self._params_dirty
                else self._save_model()}

    def restore(self, state: dict[str, Any]) -> None:
        """Continue from an envelope of :meth:`state` (or raise the error it carries)."""
        if "error" in state:
            raise StateError(self.MODEL_NAME, state["error"])
        new = state["values"]
        same_model = (self._model is not None and not self._params_dirty
                      and all(new[v.type][v.vr - self.TABLE.block(v.type).start]
                              == self._values[v.type][v.vr - self.TABLE.block(v.type).start]
                              for v in self.TABLE if v.causality == "parameter"))
        for t in TYPES:
            self._values[t][:] = new[t]
        self._initialized = bool(state["initialized"])
        saved = state[self.MODEL_STATE_KEY]
        if saved is not None:
            if not same_model:
                self._params_dirty = True
                self._ensure_model()
            self._load_model(saved)
            self._copy_outputs()
        self._params_dirty = bool(state["params_dirty"]) or saved is None
        self._inputs_dirty = True

    @staticmethod
    def state_to_bytes(state: dict[str, Any]) -> bytes:
        """The envelope as UTF-8 JSON."""
        return json.dumps(state).encode("utf-8")

    @classmethod
    def state_from_bytes(cls, data: bytes) -> dict[str, Any]:
        """Inverse of :meth:`state_to_bytes`. Never raises: bad data gives
        ``{"error": reason}``, which :meth:`restore` raises as :class:`StateError`."""
        try:
            out = json.loads(bytes(data).decode("utf-8"))
            if isinstance(out, dict) and {"values", "initialized", "params_dirty",
                                          cls.MODEL_STATE_KEY} <= set(out):
                return out
            return {"error": f"lacks the {cls.MODEL_NAME} fields"}
        except (UnicodeDecodeError, ValueError) as exc:
            return {"error": f"is not {cls.MODEL_NAME} JSON: {exc}"}

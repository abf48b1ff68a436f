"""The component protocol of the master, and the base class of in-process components.

Every component, FMU or Python, is stepped by the master through the same calls:

``setup(t0, t_stop)`` → ``set_start(values)`` → ``initialize()`` → per tick
``write_inputs()`` (push ``u``), ``do_step(t_k, h)`` → ``read_outputs()`` (refresh ``y``) →
``terminate()`` → ``free()``.

The master binds, before the run, which inputs and outputs it uses (``bind``); the component
then owns two ``float64`` buffers: ``u`` (bound inputs, in bind order) and ``y`` (bound
outputs). Values move through them without per-variable calls.

Timing contract
---------------
* **FMUs** (co-simulation): after ``do_step(t_k, h)`` their outputs are the values at
  ``t_{k+1}``.
* **In-process components** are discrete-time blocks sampled at the tick: ``do_step(t_k, h)``
  reads ``u`` (inputs at ``t_k``), writes ``y`` (outputs at ``t_k``, held over
  ``[t_k, t_{k+1})``, may depend on ``u`` directly) and advances any internal state to
  ``t_{k+1}``. A controller is such a block.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.variables import Variable

__all__ = ["Component", "PythonComponent"]


@runtime_checkable
class Component(Protocol):
    """What the master needs from a component (see the module docstring)."""

    name: str
    in_process: bool
    u: np.ndarray
    y: np.ndarray

    @property
    def variables(self) -> Mapping[str, Variable]:
        """All variables by name."""
        ...

    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Allocate ``u`` and ``y`` for these inputs and outputs (names, in order)."""
        ...

    def setup(self, t0: float, t_stop: float | None) -> None:
        """Instantiate and set up the experiment [s]."""
        ...

    def set_start(self, values: Mapping[str, object]) -> None:
        """Set parameters and start values (by variable name) before initialisation."""
        ...

    def initialize(self) -> None:
        """Finish initialisation; afterwards ``read_outputs`` gives the values at t0."""
        ...

    def write_inputs(self) -> None:
        """Push the bound inputs in ``u`` into the component."""
        ...

    def do_step(self, t: float, h: float) -> bool:
        """Advance from ``t`` to ``t + h`` [s]; ``False`` means discard (end the run)."""
        ...

    def read_outputs(self) -> None:
        """Refresh ``y`` with the bound outputs."""
        ...

    def terminate(self) -> None:
        """End the experiment normally."""
        ...

    def free(self) -> None:
        """Release every resource; safe to call more than once and after errors."""
        ...


class PythonComponent:
    """Base class of in-process components: declare names, implement :meth:`step`.

    Subclasses pass their input and output names (and optional parameter defaults) to
    ``__init__`` and implement ``step(t, h)``, which reads ``self.inputs`` (an array over
    *all* declared inputs, in declaration order) and writes ``self.outputs`` (all declared
    outputs). Unconnected inputs keep their start value (0.0 unless given).

    Parameters
    ----------
    name : str
        Component name in the master.
    inputs, outputs : sequence of str
        Variable names (``y[1]`` …). All are of type Real.
    input_start : mapping, optional
        Start values of inputs by name (default 0.0).
    """

    in_process = True

    def __init__(self, name: str, *, inputs: Sequence[str], outputs: Sequence[str],
                 input_start: Mapping[str, float] | None = None) -> None:
        self.name = name
        self.input_names = tuple(inputs)
        self.output_names = tuple(outputs)
        duplicated = {n for n in self.input_names + self.output_names
                      if (self.input_names + self.output_names).count(n) > 1}
        if duplicated:
            raise ComponentError(name, f"duplicate variable names {sorted(duplicated)}")
        self._vars: dict[str, Variable] = {}
        for i, n in enumerate(self.input_names):
            self._vars[n] = Variable(name=n, causality="input", type="Real",
                                     value_reference=i, start=0.0)
        for i, n in enumerate(self.output_names):
            self._vars[n] = Variable(name=n, causality="output", type="Real",
                                     value_reference=i, start=0.0)
        self.inputs = np.zeros(len(self.input_names))   # all declared inputs
        self.outputs = np.zeros(len(self.output_names))  # all declared outputs
        for n, v in (input_start or {}).items():
            self.inputs[self._index(n, "input")] = float(v)
        self._u_idx = np.zeros(0, dtype=np.intp)
        self._y_idx = np.zeros(0, dtype=np.intp)
        self._u_all = self._y_all = False
        self.u = np.zeros(0)
        self.y = np.zeros(0)

    def _index(self, n: str, causality: str) -> int:
        var = self._vars.get(n)
        if var is None or var.causality != causality:
            raise ComponentError(self.name, f"has no {causality} named {n!r}")
        return var.value_reference

    @property
    def variables(self) -> Mapping[str, Variable]:
        """All declared variables by name (inputs and outputs, type Real)."""
        return self._vars

    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Select the inputs fed by the master and the outputs it reads."""
        self._u_idx = np.array([self._index(n, "input") for n in inputs], dtype=np.intp)
        self._y_idx = np.array([self._index(n, "output") for n in outputs], dtype=np.intp)
        # when everything is bound in declaration order, share the arrays (no copies)
        self._u_all = np.array_equal(self._u_idx, np.arange(len(self.input_names)))
        self._y_all = np.array_equal(self._y_idx, np.arange(len(self.output_names)))
        self.u = self.inputs if self._u_all else self.inputs[self._u_idx].copy()
        self.y = self.outputs if self._y_all else np.zeros(len(self._y_idx))

    def setup(self, t0: float, t_stop: float | None) -> None:
        """Remember the experiment's start time [s]; override to build state."""
        self.t0 = t0
        self.t_stop = t_stop

    def set_start(self, values: Mapping[str, object]) -> None:
        """Set start values of inputs (the only start values in-process blocks take)."""
        for n, v in values.items():
            self.inputs[self._index(n, "input")] = float(v)  # type: ignore[arg-type]
        if not self._u_all:
            self.u[:] = self.inputs[self._u_idx]

    def initialize(self) -> None:
        """Reset internal state; override when the block has any."""

    def write_inputs(self) -> None:
        """Copy the bound inputs into :attr:`inputs` (nothing to do when they are shared)."""
        if not self._u_all:
            self.inputs[self._u_idx] = self.u

    def do_step(self, t: float, h: float) -> bool:
        """Run :meth:`step` and publish the bound outputs; returns its verdict."""
        ok = self.step(t, h)
        if not self._y_all:
            self.y[:] = self.outputs[self._y_idx]
        return ok is not False

    def step(self, t: float, h: float) -> bool | None:
        """Compute :attr:`outputs` at ``t`` from :attr:`inputs` [s]; override.

        Returning ``False`` asks the master to end the run (like ``fmi2Discard``).
        """
        raise NotImplementedError

    def read_outputs(self) -> None:
        """Outputs are already in ``y`` after :meth:`do_step`."""

    def terminate(self) -> None:
        """Nothing to do by default."""

    def free(self) -> None:
        """Nothing to do by default."""

"""One run's value vector and components, advanced one tick at a time by either algorithm.

:class:`Coupling` holds what :meth:`orchestrator.cosim.master.Master.run` builds for a run:
the value vector ``V`` (the bound outputs of all components, in component order), the
in-process components and the FMUs with their gather indices into ``V``, the recorder and
the stop signals. :meth:`Coupling.gauss_seidel_tick` and :meth:`Coupling.jacobi_tick` are
the two coupling algorithms (semantics in :mod:`orchestrator.cosim.master`); both advance
the in-process components, observe the tick (stop signals, recording, finiteness), then
step the FMUs, and differ only in where inputs are read from and when FMU outputs are read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from orchestrator.cosim.component import Component
from orchestrator.cosim.connections import split_name
from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.events import step_to_event
from orchestrator.cosim.recording import Recorder

__all__ = ["Coupling", "Ending"]

_Slot = tuple[Component, "np.ndarray | None", slice]  # component, gather (None: no inputs), V slice


@dataclass(frozen=True)
class Ending:
    """Why a run ended before its last tick without an exception."""

    status: str
    reason: str
    signal: str | None = None


class Coupling:
    """The state one run's ticks work on.

    Parameters
    ----------
    components : sequence of Component
        In stepping order, already bound.
    gather : mapping of str to (m,) int array
        Per component, the positions in ``V`` of its bound inputs' sources.
    slices : mapping of str to slice
        Per component, its bound outputs in ``V``.
    n_values : int
        Length of ``V``.
    stops : sequence of (int, str, str)
        ``(position in V, signal name, reason)`` of each stop signal.
    recorder : Recorder
    rec_idx : (r,) int array
        Positions in ``V`` of the recorded columns.
    record_every, n_steps : int
        Record every n-th tick; number of steps N (tick N is recorded, not stepped).
    h : float
        Communication step [s].
    value_names : sequence of str
        Qualified name of each position of ``V`` (for errors).
    events : mapping of str to (b,) int array, optional
        Per FMU stepped to its events (:mod:`orchestrator.cosim.events`), the positions in
        its ``y`` of its bound Boolean outputs; empty: fixed steps only.

    Attributes
    ----------
    located : list of (str, float)
        ``(component, time [s])`` of every event located.
    """

    def __init__(self, components: Sequence[Component], *, gather: Mapping[str, np.ndarray],
                 slices: Mapping[str, slice], n_values: int,
                 stops: Sequence[tuple[int, str, str]], recorder: Recorder,
                 rec_idx: np.ndarray, record_every: int, n_steps: int, h: float,
                 value_names: Sequence[str],
                 events: Mapping[str, np.ndarray] | None = None) -> None:
        self.V = np.zeros(n_values)
        self.components = list(components)
        self.slices = slices

        def slot(c: Component) -> _Slot:
            g = gather[c.name]
            return c, (g if len(g) else None), slices[c.name]

        self.inproc = [slot(c) for c in self.components if c.in_process]
        self.fmus = [slot(c) for c in self.components if not c.in_process]
        self.stops = list(stops)
        self.recorder = recorder
        self.rec_idx: np.ndarray | slice = rec_idx
        if np.array_equal(rec_idx, np.arange(n_values)):
            self.rec_idx = slice(None)  # recording everything, in order: no gather needed
        self.every, self.n, self.h = record_every, n_steps, h
        self.value_names = list(value_names)
        self.current: Component | None = None  # the component being called (for errors)
        self.started: list[Component] = []
        self.ending: Ending | None = None
        self.last_k = -1
        self.events = dict(events or {})
        self.located: list[tuple[str, float]] = []

    def start(self, t0: float, t_stop: float,
              start_values: Mapping[str, Mapping[str, object]]) -> None:
        """Set up and initialise every component and read its outputs at ``t0`` [s]."""
        for c in self.components:
            self.current = c
            self.started.append(c)
            c.setup(t0, t_stop)
            if start_values.get(c.name):
                c.set_start(start_values[c.name])
        for c in self.components:
            self.current = c
            c.initialize()
            c.read_outputs()
            self.V[self.slices[c.name]] = c.y

    # ------------------------------------------------------------------ the two algorithms
    def gauss_seidel_tick(self, k: int, t: float) -> bool:
        """Tick ``k`` at ``t`` [s], every input read from the latest values; ``False`` ends
        the run (after its last tick, a stop signal or a discard)."""
        V = self.V
        return (self._advance(self.inproc, V, t) and self._observe(k, t)
                and self._advance(self.fmus, V, t))

    def jacobi_tick(self, k: int, t: float) -> bool:
        """Tick ``k`` at ``t`` [s], every input read from the values at the tick's start;
        ``False`` ends the run."""
        src = self.V.copy()
        if not self._advance(self.inproc, src, t) or not self._observe(k, t):
            return False
        for c, g, _ in self.fmus:
            if g is not None:
                np.take(src, g, out=c.u)
        for c, g, _ in self.fmus:
            self.current = c
            if g is not None:
                c.write_inputs()
            if not self._step(c, t):
                return self._discarded(c, t)
        for c, _, sl in self.fmus:
            self.current = c
            c.read_outputs()
            self.V[sl] = c.y
        return True

    # ------------------------------------------------------------------ shared phases
    def _advance(self, slots: Sequence[_Slot], src: np.ndarray, t: float) -> bool:
        """Each component in turn: inputs gathered from ``src``, step, outputs into ``V``
        (an FMU's read after its step; an in-process block's are there after it)."""
        V = self.V
        for c, g, sl in slots:
            self.current = c
            if g is not None:
                np.take(src, g, out=c.u)
                c.write_inputs()
            if not self._step(c, t):
                return self._discarded(c, t)
            if not c.in_process:
                c.read_outputs()
            V[sl] = c.y
        return True

    def _step(self, c: Component, t: float) -> bool:
        """``c.do_step(t, h)``, or stepped to its events when it is one of :attr:`events`."""
        flags = self.events.get(c.name)
        if flags is None:
            return c.do_step(t, self.h)
        ok, event = step_to_event(c, t, self.h, flags)
        if event is not None:
            self.located.append((c.name, event))
        return ok

    def _observe(self, k: int, t: float) -> bool:
        """Stop signals, recording and the finiteness check of tick ``k``; ``False`` when
        the run ends here (a stop signal, or the last tick)."""
        V = self.V
        for i, s, r in self.stops:
            if V[i] != 0.0:
                self.ending = Ending("stopped", f"{r} ({s} became {V[i]:g}) at t = {t:.6f} s",
                                     s)
                break
        if k % self.every == 0 or k == self.n or self.ending is not None:
            self.recorder.append(k, V[self.rec_idx])
        self.last_k = k
        if self.ending is not None:
            return False
        if not math.isfinite(V.sum()) and not np.isfinite(V).all():
            bad = self.value_names[int(np.flatnonzero(~np.isfinite(V))[0])]
            raise ComponentError(split_name(bad)[0], f"output {bad} is not finite", time=t)
        return k != self.n

    def _discarded(self, c: Component, t: float) -> bool:
        why = getattr(c, "end_reason", None) or "fmi2DoStep returned fmi2Discard"
        self.ending = Ending("discarded", f"{c.name} ended the run at t = {t:.6f} s"
                             if c.in_process else f"{c.name}: {why} at t = {t:.6f} s")
        return False

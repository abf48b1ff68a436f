r"""The co-simulation master: fixed communication step, Gauss–Seidel or Jacobi, recording.

Semantics (one tick per communication point :math:`t_k = t_0 + k h`, ``k`` an integer):

1. *Evaluate*: in-process components, in the given order, read their inputs and compute their
   outputs at :math:`t_k` (FMU outputs are at :math:`t_k` here).
2. *Record* the row of :math:`t_k`; check the stop signals and that every value is finite.
3. *Step*: FMUs, in the given order, take their inputs and ``fmi2DoStep(t_k, h)``; their
   outputs are then at :math:`t_{k+1}`.

**Gauss–Seidel** (default) reads the latest values: a controller (in-process) sees the plant
outputs :math:`y_k` and the plant steps over :math:`[t_k, t_{k+1}]` with the new command
:math:`u_k = C(y_k)` (Simulink leading Adams; only the zero-order hold's delay). An FMU later
in the order sees an earlier FMU's outputs at :math:`t_{k+1}`. **Jacobi** reads every input
from a snapshot taken at the start of the tick: the plant then steps with
:math:`u_{k-1} = C(y_{k-1})`, one communication step more delay in the loop, but the order of
the components does not matter.

The last tick :math:`t_N` is evaluated and recorded but not stepped, so a completed run has
``N + 1`` rows (``record_every`` thins them, keeping the first and last).
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from confcheck import ConfigError
from orchestrator.cosim.component import Component
from orchestrator.cosim.config import ALGORITHMS, MasterConfig
from orchestrator.cosim.connections import (
    Connection,
    check_connections,
    parse_connection,
    split_name,
)
from orchestrator.cosim.coupling import Coupling
from orchestrator.cosim.errors import ComponentError, ConnectionCheckError, FMIStatusError
from orchestrator.cosim.events import can_roll_back
from orchestrator.cosim.interrupt import StopRequest
from orchestrator.cosim.recording import Recorder, select_names
from orchestrator.cosim.result import RunResult, Status
from orchestrator.cosim.variables import RECORD_DTYPE

__all__ = ["ALGORITHMS", "Master", "MasterConfig", "RunResult", "Status"]


class Master:
    """Steps components on a fixed grid and moves values along connections.

    Parameters
    ----------
    components : sequence of Component
        In stepping order (names unique, without dots).
    connections : sequence of str, (str, str) or Connection
        ``"src_comp.output -> dst_comp.input"``.
    config : MasterConfig
    start_values : mapping, optional
        ``{component: {variable: value}}`` parameters and start values.
    record : sequence of str or None, optional
        Names or glob patterns of ``comp.var`` to record (outputs, or connected inputs,
        which record their source); ``None`` records every numeric output.
    outputs : sequence of str, optional
        Extra outputs to read each tick although nothing consumes them (``comp.var`` or
        glob patterns; ``exocosim simulate`` passes all outputs).
    stop_signals : mapping of str to str, optional
        ``{"plant.fallen": "fallen"}``: end the run with status ``stopped`` when the value
        becomes non-zero; the text is the reason.

    Raises
    ------
    ConnectionCheckError
        Any unknown name, wrong causality or type, in connections, records or stop signals.
    """

    def __init__(self, components: Sequence[Component],
                 connections: Sequence[str | tuple[str, str] | Connection],
                 *, config: MasterConfig,
                 start_values: Mapping[str, Mapping[str, object]] | None = None,
                 record: Sequence[str] | None = None,
                 outputs: Sequence[str] = (),
                 stop_signals: Mapping[str, str] | None = None) -> None:
        self.config = config
        self.components = list(components)
        self.by_name: dict[str, Component] = {}
        problems: list[str] = []
        for c in self.components:
            if "." in c.name or not c.name:
                problems.append(f"component name {c.name!r} must be non-empty without dots")
            if c.name in self.by_name:
                problems.append(f"two components named {c.name!r}")
            self.by_name[c.name] = c
        conns: list[Connection] = []
        for spec in connections:
            try:
                conns.append(parse_connection(spec))
            except ValueError as exc:
                problems.append(str(exc))
        try:
            self.connections = check_connections(self.by_name, conns)
        except ConnectionCheckError as exc:
            problems.extend(exc.problems)
        for comp, values in (start_values or {}).items():
            if comp not in self.by_name:
                problems.append(f"start values for unknown component {comp!r}")
                continue
            for var in values:
                if var not in self.by_name[comp].variables:
                    problems.append(f"start value {comp}.{var}: no such variable")
        self.start_values = {k: dict(v) for k, v in (start_values or {}).items()}
        self.stop_signals = dict(stop_signals or {})
        outputs_all = [f"{c.name}.{v.name}" for c in self.components
                       for v in c.variables.values() if v.causality == "output" and v.numeric]
        wanted = self._expand(outputs, outputs_all, "outputs", problems)
        for s in self.stop_signals:
            if s not in outputs_all:
                problems.append(f"stop signal {s}: not a numeric output of any component")
        if record is not None:  # report bad record names together with the rest
            self._expand(record, outputs_all + [c.dst for c in conns], "record", problems)
        if problems:
            raise ConnectionCheckError(problems)
        self._bind(wanted + list(self.stop_signals), record, problems)
        if problems:
            raise ConnectionCheckError(problems)

    @staticmethod
    def _expand(patterns: Sequence[str], available: list[str], where: str,
                problems: list[str]) -> list[str]:
        try:
            return select_names(available, list(patterns), where=where)
        except LookupError as exc:
            problems.append(str(exc.args[0]))
            return []

    def _bind(self, extra_outputs: list[str], record: Sequence[str] | None,
              problems: list[str]) -> None:
        src_of = {c.dst: c.src for c in self.connections}
        needed = set(src_of.values()) | set(extra_outputs)
        recordable_out = [f"{c.name}.{v.name}" for c in self.components
                          for v in c.variables.values() if v.causality == "output"
                          and v.numeric]
        if record is None:
            rec_names = list(recordable_out)
        else:
            available = recordable_out + [d for d in src_of]
            rec_names = self._expand(record, available, "record", problems)
        needed |= {src_of.get(n, n) for n in rec_names}
        # global value vector: bound outputs of all components, in component order
        self._slices: dict[str, slice] = {}
        self._index: dict[str, int] = {}
        inputs_of: dict[str, list[str]] = {}
        pos = 0
        for c in self.components:
            outs = [v.name for v in c.variables.values()
                    if v.causality == "output" and f"{c.name}.{v.name}" in needed]
            fed = {split_name(d)[1] for d in src_of if split_name(d)[0] == c.name}
            ins = [v.name for v in c.variables.values() if v.name in fed]  # declared order
            c.bind(ins, outs)
            inputs_of[c.name] = ins
            self._slices[c.name] = slice(pos, pos + len(outs))
            for j, o in enumerate(outs):
                self._index[f"{c.name}.{o}"] = pos + j
            pos += len(outs)
        self._n_values = pos
        self._gather = {
            c.name: np.array([self._index[src_of[f"{c.name}.{i}"]]
                              for i in inputs_of[c.name]], dtype=np.intp)
            for c in self.components}
        self.record_names = rec_names
        self._rec_idx = np.array([self._index[src_of.get(n, n)] for n in rec_names],
                                 dtype=np.intp)
        types = {}
        for n in rec_names:
            comp, var = split_name(src_of.get(n, n))
            types[n] = RECORD_DTYPE[self.by_name[comp].variables[var].type]
        self._rec_dtypes = [types[n] for n in rec_names]
        self._stop = [(self._index[s], s, r) for s, r in self.stop_signals.items()]
        self._value_names = [""] * pos
        for n, i in self._index.items():
            self._value_names[i] = n
        self._events = self._event_flags() if self.config.event_detection else {}

    def _event_flags(self) -> dict[str, np.ndarray]:
        """Per FMU that can roll back, the positions in its ``y`` of its bound Boolean
        outputs (the events of ``event_detection``).

        Raises
        ------
        ConfigError
            No FMU of the run can be stepped to its events.
        """
        out = {}
        for c in self.components:
            sl = self._slices[c.name]
            names = [self._value_names[i].split(".", 1)[1] for i in range(sl.start, sl.stop)]
            flags = [j for j, n in enumerate(names) if c.variables[n].type == "Boolean"]
            if flags and can_roll_back(c):
                out[c.name] = np.array(flags, dtype=np.intp)
        if not out:
            raise ConfigError(self.config._key("event_detection"),
                              "no in-process FMU of the run can get and set its state and "
                              "has a Boolean output bound")
        return out

    def value_index(self, qualified: str) -> int:
        """Position of a bound output in the master's value vector (for tests and hooks)."""
        return self._index[qualified]

    # ------------------------------------------------------------------ run
    def run(self, progress: Callable[[int], None] | None = None,
            progress_every: int = 1000, stop_request: StopRequest | None = None) -> RunResult:
        """Run the experiment; never raises for failures during the run.

        Parameters
        ----------
        progress : callable, optional
            Called with the number of steps done every ``progress_every`` ticks.
        stop_request : StopRequest, optional
            Checked once per tick; when ``requested`` the run ends as ``interrupted``. The
            start-up and the loop run inside its :meth:`~StopRequest.stepping`, which tells
            a repeated signal that a component call may be hung (see
            :mod:`orchestrator.cosim.interrupt`).

        Returns
        -------
        RunResult
            With ``status`` and the rows recorded so far; every component is terminated
            (where FMI allows) and freed, also on error and on ``KeyboardInterrupt``.
        """
        cfg = self.config
        n = cfg.n_steps
        t0, h = cfg.start_time, cfg.step
        rec = Recorder(self.record_names, self._rec_dtypes, n // cfg.record_every + 2,
                       t0=t0, h=h)
        run = Coupling(self.components, gather=self._gather, slices=self._slices,
                       n_values=self._n_values, stops=self._stop, recorder=rec,
                       rec_idx=self._rec_idx, record_every=cfg.record_every, n_steps=n, h=h,
                       value_names=self._value_names,
                       events=self._events)
        tick = run.jacobi_tick if cfg.algorithm == "jacobi" else run.gauss_seidel_tick
        request = stop_request if stop_request is not None else StopRequest()
        status, reason, signal, err = "completed", "", None, None
        t = t0
        wall0 = _time.perf_counter()
        try:
            with request.stepping():
                run.start(t0, cfg.time(n), self.start_values)
                for k in range(n + 1):
                    t = t0 + k * h
                    if request.requested:
                        status = "interrupted"
                        reason = (f"interrupted by {request.signal_name or 'request'} "
                                  f"at t = {t:.6f} s")
                        break
                    if not tick(k, t):
                        break
                    if progress is not None and (k + 1) % progress_every == 0:
                        progress(k + 1)
            if run.ending is not None:
                status, reason, signal = run.ending.status, run.ending.reason, run.ending.signal
        except KeyboardInterrupt as exc:
            by = f" by {request.signal_name}" if request.signal_name else ""
            status, reason, err = "interrupted", f"interrupted{by} at t = {t:.6f} s", exc
        except Exception as exc:  # noqa: BLE001 (any failure ends the run with its status)
            if not isinstance(exc, (FMIStatusError, ComponentError)):
                name = run.current.name if run.current is not None else "master"
                wrapped = ComponentError(name, f"{type(exc).__name__}: {exc}", time=t)
                wrapped.__cause__ = exc
                exc = wrapped
            status, reason, err = "error", str(exc), exc
            if request.requested:
                # a repeated signal ended a call that never returned (a hung Python FMU
                # turns the KeyboardInterrupt into fmi2Fatal): still an interruption
                status = "interrupted"
                reason = (f"interrupted by {request.signal_name or 'request'} "
                          f"at t = {t:.6f} s ({exc})")
        finally:
            self._shutdown(run.started, status)
        if err is None and self._shutdown_error is not None:
            status, err = "error", self._shutdown_error
            reason = str(err)
        wall = _time.perf_counter() - wall0
        steps = max(run.last_k, 0)
        return RunResult(records=rec.to_array(), status=status, reason=reason,
                         stop_signal=signal, n_steps=steps, end_time=cfg.time(steps),
                         wall_time=wall, comm_step=h, error=err, events=tuple(run.located))

    def _shutdown(self, started: list[Component], status: str) -> None:
        """Terminate the started components (where FMI allows) and free all of them.

        Components are single-use: after a run every one is freed. The first error of a
        run that had none is kept in ``_shutdown_error``.
        """
        self._shutdown_error: BaseException | None = None
        for c in reversed(started):
            try:
                c.terminate()
            except Exception as exc:  # noqa: BLE001 (keep shutting the others down)
                if self._shutdown_error is None and status != "error":
                    self._shutdown_error = exc
        for c in reversed(self.components):
            try:
                c.free()
            except Exception as exc:  # noqa: BLE001 (keep freeing the others)
                if self._shutdown_error is None and status != "error":
                    self._shutdown_error = exc

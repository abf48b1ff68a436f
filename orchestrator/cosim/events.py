r"""Event-friendly stepping: end an FMU's step where one of its Boolean outputs rises.

With ``MasterConfig(event_detection=True)`` each FMU that can get and set its FMU state and
has Boolean outputs bound is stepped by :func:`step_to_event`: its state is saved at
:math:`t_k`, the step :math:`[t_k, t_k + h]` taken; when a bound Boolean output went from
0 to 1 (a foot touching down: ``contact_right``), the state is restored and the instant is
located by bisection to :math:`h / 2^{n}` (:data:`ITERATIONS` = n), then the step is taken
as two FMU steps :math:`[t_k, t_e]` and :math:`[t_e, t_k + h]` with the inputs held, so the
FMU's own integration has a step boundary at the event. The master's grid
(:math:`t_k = t_0 + k h`), the inputs and every other component are unchanged; FMI 2 does
it with ``fmi2GetFMUstate``/``fmi2SetFMUstate`` rollback, FMI 3 with its FMU-state calls
(the pythonfmu3 FMUs here cannot return early from ``fmi3DoStep``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["ITERATIONS", "can_roll_back", "step_to_event"]

ITERATIONS = 10
"""Bisection steps: the event is located to h / 2**10 (about 1 µs at h = 1 ms)."""


def can_roll_back(c: Any) -> bool:
    """Whether component ``c`` is an in-process FMU whose state can be saved and restored."""
    md = getattr(c, "model_description", None)
    cs = getattr(md, "coSimulation", None)
    return (not c.in_process and hasattr(c, "fmi") and cs is not None
            and bool(getattr(cs, "canGetAndSetFMUstate", False)))


def _rose(before: np.ndarray, after: np.ndarray) -> bool:
    return bool(np.any((after != 0.0) & (before == 0.0)))


def step_to_event(c: Any, t: float, h: float, flags: np.ndarray) -> tuple[bool, float | None]:
    """Step FMU ``c`` from ``t`` by ``h`` [s], ending a sub-step where an output of ``c.y``
    at ``flags`` rises (module docstring).

    Returns
    -------
    ok : bool
        ``False`` when a step was discarded.
    event : float or None
        The located event time [s], None when no flag rose.
    """
    before = c.y[flags].copy()
    state = c.fmi.get_fmu_state()
    try:
        if not c.do_step(t, h):
            return False, None
        c.read_outputs()
        if not _rose(before, c.y[flags]):
            return True, None
        lo, hi = 0.0, h
        for _ in range(ITERATIONS):
            mid = 0.5 * (lo + hi)
            c.fmi.set_fmu_state(state)
            if not c.do_step(t, mid):
                return False, None
            c.read_outputs()
            if _rose(before, c.y[flags]):
                hi = mid
            else:
                lo = mid
        c.fmi.set_fmu_state(state)
        ok = c.do_step(t, hi) and c.do_step(t + hi, h - hi)
        return ok, t + hi
    finally:
        c.fmi.free_fmu_state(state)

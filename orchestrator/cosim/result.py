"""What a run produced: :class:`RunResult`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

__all__ = ["RunResult", "Status"]

Status = Literal["completed", "stopped", "discarded", "error", "interrupted"]


@dataclass(kw_only=True)
class RunResult:
    """What a run produced, also when it stopped early.

    Attributes
    ----------
    records : numpy structured array
        ``time`` [s] and one field per recorded ``comp.var``.
    status : str
        ``completed``, ``stopped`` (a stop signal fired), ``discarded`` (an FMU returned
        ``fmi2Discard``), ``error`` or ``interrupted``.
    reason : str
        One line saying why it stopped ("" when completed).
    stop_signal : str or None
        The stop signal (``plant.fallen``) that fired, if any.
    n_steps : int
        Ticks evaluated after t0, i.e. the run reached ``t0 + n_steps·h`` [-].
    end_time : float
        ``t0 + n_steps·h``, the last tick evaluated (and, with ``record_every = 1`` or when
        a stop signal fired, recorded) [s].
    wall_time : float
        Wall-clock time of the run: set-up, loop and shutdown [s].
    comm_step : float
        Communication step h [s].
    error : BaseException or None
        The exception that ended the run.
    events : tuple of (str, float)
        ``(component, time [s])`` of each event located by ``event_detection`` (empty
        without it).
    """

    records: np.ndarray
    status: str
    reason: str = ""
    stop_signal: str | None = None
    n_steps: int = 0
    end_time: float = 0.0
    wall_time: float = 0.0
    comm_step: float = 0.0
    error: BaseException | None = field(default=None, repr=False)
    events: tuple[tuple[str, float], ...] = ()

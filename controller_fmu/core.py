"""The walking controller as a plain class: walking reference, stabiliser, one joint law.

Exactly what the in-process system of a stabilised walk computes per tick
(:mod:`orchestrator.exo.walking`): at sample time ``t_k`` the stabiliser turns the measured
plant outputs into the joint references of sample ``k = round((t_k - t_0)/dt_ref)`` and the
joint law turns measurements and references into torques.

State (:meth:`ExoController.snapshot` / :meth:`restore`, :meth:`save_state` /
:meth:`load_state`) is every mutable part of the stabiliser and of the law (offsets,
filters, re-anchoring shifts, integrators, TDE delay line, last sample time); the plan, the
walking reference and the nominal model are rebuilt from the settings and shared.
"""

from __future__ import annotations

import copy
import io
import pickle
from typing import Any

import numpy as np
from numpy.typing import NDArray

from controller.factory import make_controller
from controller.gait.planner import plan_gait
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import Stabilizer
from controller.tuning import preset_tuning
from controller_fmu.settings import ControllerSettings
from controller_fmu.variables import INPUTS
from plant_fmu.params import N_JOINTS

__all__ = ["N_INPUTS", "ExoController"]

N_INPUTS = len(INPUTS)
"""Length of the input vector (:data:`controller_fmu.variables.INPUTS` order)."""

_SAFE_MODULES = ("numpy", "collections", "controller.", "plant_fmu.", "copyreg")


class _Pickler(pickle.Pickler):
    def __init__(self, file: io.BytesIO, shared: dict[int, str]) -> None:
        super().__init__(file, protocol=pickle.HIGHEST_PROTOCOL)
        self._shared = shared

    def persistent_id(self, obj: Any) -> str | None:
        return self._shared.get(id(obj))


class _Unpickler(pickle.Unpickler):
    def __init__(self, file: io.BytesIO, shared: dict[str, object]) -> None:
        super().__init__(file)
        self._shared = shared

    def persistent_load(self, pid: Any) -> object:
        try:
            return self._shared[pid]
        except KeyError:
            raise pickle.UnpicklingError(f"unknown shared object {pid!r}") from None

    def find_class(self, module: str, name: str) -> Any:
        if module == "builtins" and name in ("set", "frozenset", "slice", "complex"):
            return super().find_class(module, name)
        if not any(module == m or module.startswith(m) for m in _SAFE_MODULES):
            raise pickle.UnpicklingError(f"{module}.{name} is not part of a controller state")
        return super().find_class(module, name)


class ExoController:
    """Planned walk + stabiliser + joint law (see the module docstring).

    Parameters
    ----------
    settings : ControllerSettings

    Raises
    ------
    ConfigError, PlanningError
        Settings the law factory rejects, or a gait that cannot be planned.
    """

    def __init__(self, settings: ControllerSettings) -> None:
        self.settings = settings
        p = settings.params
        self.plan = plan_gait(settings.gait, p)
        stab = settings.stabilizer.for_actuators(settings.actuators)  # the preset's filter
        self.reference = walking_reference(self.plan, p, stab)
        t = self.reference.t
        self._t0 = float(t[0])
        self._dt_ref = float(t[1] - t[0])
        self.stabilizer = Stabilizer(self.reference, p, stab, settings.dt)
        self.law = make_controller(settings.controller_type, dt=settings.dt,
                                   model="exoskeleton", overrides=dict(settings.overrides),
                                   params=p, tuning=preset_tuning(settings.actuators))
        s = self.stabilizer
        shared = {"reference": self.reference, "plan": self.plan, "params": p,
                  "stabilizer_config": settings.stabilizer, "law_config": self.law.config,
                  "stabilizer_table": s.table, "stabilizer_constants": s.constants[0],
                  "stabilizer_int_constants": s.constants[1]}
        self._shared_by_name: dict[str, object] = shared
        self._shared_ids = {id(v): k for k, v in shared.items()}
        self.q_ref = np.array(self.reference.q[0], dtype=float)
        self.tau = np.zeros(N_JOINTS)

    @property
    def start_time(self) -> float:
        """First sample time of the walking reference [s]."""
        return self._t0

    @property
    def stop_time(self) -> float:
        """Last sample time of the walking reference [s]."""
        return float(self.reference.t[-1])

    def reset(self) -> None:
        """Forget all memory (stabiliser and law), outputs back to their initial values."""
        self.stabilizer.reset()
        self.law.reset()
        self.q_ref = np.array(self.reference.q[0], dtype=float)
        self.tau = np.zeros(N_JOINTS)

    def step(self, t: float, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Torques for sample time ``t`` from the inputs ``x``.

        Parameters
        ----------
        t : float
            Sample time [s].
        x : (N_INPUTS,) ndarray
            Measured plant outputs in :data:`~controller_fmu.variables.INPUTS` order.

        Returns
        -------
        tau : (10,) ndarray [N·m]
            Also kept in :attr:`tau`; the tracked reference is in :attr:`q_ref` [rad].

        Raises
        ------
        ControllerError
            Non-finite inputs or a time that does not advance by ``dt``.
        """
        k = round((t - self._t0) / self._dt_ref)
        q_ref, dq_ref, ddq_ref = self.stabilizer.step(
            k, x[0:10], x[30:33], (x[33], x[34]), (x[35:37], x[37:39]), x[39:42])
        self.tau = self.law.step(t, x[0:10], x[10:20], x[20:30], q_ref, dq_ref, ddq_ref)
        self.q_ref = q_ref
        return self.tau

    # ------------------------------------------------------------------ state
    def _memo(self) -> dict[int, object]:
        return {id(v): v for v in self._shared_by_name.values()}

    def snapshot(self) -> tuple[Any, ...]:
        """An independent copy of the memory (shares the plan, reference and model)."""
        return copy.deepcopy((self.stabilizer, self.law, self.q_ref, self.tau), self._memo())

    def restore(self, snap: tuple[Any, ...]) -> None:
        """Continue from ``snap`` (a :meth:`snapshot` of a controller with these settings)."""
        self.stabilizer, self.law, self.q_ref, self.tau = copy.deepcopy(snap, self._memo())

    def save_state(self) -> bytes:
        """The memory as bytes (pickle, floats exact; shared objects by name)."""
        buf = io.BytesIO()
        _Pickler(buf, self._shared_ids).dump((self.stabilizer, self.law, self.q_ref,
                                              self.tau))
        return buf.getvalue()

    def load_state(self, data: bytes) -> None:
        """Inverse of :meth:`save_state`; ``ValueError`` on data that is not such a state."""
        try:
            snap = _Unpickler(io.BytesIO(bytes(data)), self._shared_by_name).load()
        except (pickle.UnpicklingError, EOFError, AttributeError, ImportError, TypeError,
                IndexError) as exc:
            raise ValueError(f"not a serialised controller state: {exc}") from exc
        if not (isinstance(snap, tuple) and len(snap) == 4
                and isinstance(snap[0], Stabilizer)):
            raise ValueError("not a serialised controller state")
        self.stabilizer, self.law, self.q_ref, self.tau = snap

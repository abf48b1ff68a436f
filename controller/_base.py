"""The common part of the three laws: time and input checks, the compiled step (private)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._checks import check_joint_array
from controller._law_kernels import G_ROWS, META, law_step, memory_rows
from controller.config import PIDConfig
from controller.errors import ControllerError

__all__ = ["LawBase", "window_samples"]

_DT_RTOL = 1e-6  # relative tolerance on the sample spacing t_k - t_{k-1} = dt
_ND, _F8 = np.ndarray, np.dtype(np.float64)
_INPUTS = ("y", "dy", "ddy", "y_ref", "dy_ref", "ddy_ref")


def window_samples(window: float, dt: float) -> int:
    """Samples of an estimate window of ``window`` [s] at period ``dt`` [s]: the nearest
    whole number, at least 1 (``window`` 0: no window)."""
    return max(1, round(window / dt))


class LawBase:
    """Common part of the three laws: checks the call and runs the compiled law.

    The law itself is :func:`controller._law_kernels.law_step` (saturation at ``tau_max``,
    conditional-integration anti-windup, the TDE delay line). Subclasses set ``_law_id``;
    the gains are the configuration's fields named by
    :data:`~controller._law_kernels.G_ROWS` (those it has).

    The memory (error integral, delay line, sliding variable) is one array, so a copy of
    the controller (``copy.deepcopy``, pickle) is a complete state.
    """

    _law_id: int = -1

    def __init__(self, config: PIDConfig) -> None:
        self.config = config
        self.dt: float = config.dt
        self.n_joints: int = config.n_joints
        n = self.n_joints
        self._G = np.zeros((len(G_ROWS), n))  # gains of the compiled law (rows G_ROWS)
        for i, name in enumerate(G_ROWS):
            v = getattr(config, name, None)
            if v is not None:
                self._G[i] = np.asarray(v, dtype=float)
        self._eps_steps = int(getattr(config, "eps_steps", 1))  # delay line [periods]
        self._estimate_ddy = bool(getattr(config, "estimate_ddy", False))  # ÿ from ẏ
        self._window = window_samples(float(getattr(config, "tde_window", 0.0)), self.dt)
        self._rows = memory_rows(self._eps_steps, self._window)
        self._mem = np.zeros((self._rows["size"], n))
        self._meta = np.zeros(len(META), dtype=np.int64)
        self._u = np.zeros(n)
        self._t_last: float | None = None
        self.u_last: NDArray[np.float64] = np.zeros(n)
        self.reset()

    # ------------------------------------------------------------------ interface
    def reset(self) -> None:
        """Forget all memory (integral, delayed samples, last time, last torque)."""
        self._t_last = None
        self._mem[:] = 0.0
        self._meta[:] = 0
        self._meta[META.index("estimate_ddy")] = int(self._estimate_ddy)
        self._meta[META.index("delay")] = self._eps_steps
        self._meta[META.index("window")] = self._window
        self.u_last = np.zeros(self.n_joints)

    def step(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike, y_ref: ArrayLike,
             dy_ref: ArrayLike, ddy_ref: ArrayLike) -> NDArray[np.float64]:
        """Torque for sample time ``t`` [N·m]; see :class:`controller.JointController`.

        Raises
        ------
        ControllerError
            ``t`` does not advance by ``dt``; an input has the wrong shape or (``ddy`` only
            where the law reads it) a non-finite entry, naming the input and joint; the
            torque is not finite (overflow of huge inputs), naming the joint. The memory
            is then unchanged.
        """
        tf = self._check_time(t)
        x = (y, dy, ddy, y_ref, dy_ref, ddy_ref)
        shape = (self.n_joints,)
        if not all(type(a) is _ND and a.dtype == _F8 and a.shape == shape for a in x):
            x = tuple(check_joint_array(name, a, self.n_joints, tf, finite=False)
                      for name, a in zip(_INPUTS, x, strict=True))
        u = self._u
        status = law_step(self._law_id, *x, self._G, self.dt, self._mem, self._meta, u)
        if status < 0:
            self._raise_bad_input(tf, x)
        if status > 0:
            raise ControllerError(f"torque u[{status}] = {float(u[status - 1])!r} is not "
                                  "finite", time=tf, joint=status)
        self._t_last = tf
        self.u_last = u.copy()
        return u.copy()

    @property
    def gains(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """``(Kp, Ki, Kd)`` per joint (copies): torque gains [N·m/rad, N·m/(rad·s),
        N·m·s/rad] for PID, error-dynamics gains [1/s², 1/s³, 1/s] for the TDE laws."""
        return self._gain("Kp"), self._gain("Ki"), self._gain("Kd")

    @property
    def integral(self) -> NDArray[np.float64]:
        """Current error integral ∫e dt per joint [rad·s] (a copy)."""
        return self._mem[self._rows["integral"]].copy()

    # ------------------------------------------------------------------ helpers
    def _gain(self, name: str) -> NDArray[np.float64]:
        """A copy of the gain row ``name`` of :data:`~controller._law_kernels.G_ROWS`."""
        return self._G[G_ROWS.index(name)].copy()

    def _memory(self, row: str) -> NDArray[np.float64]:
        """A view of one row of the law's memory (:func:`~controller._law_kernels.memory_rows`)."""
        return self._mem[self._rows[row]]

    def _raise_bad_input(self, t: float, x: tuple[NDArray[np.float64], ...]) -> None:
        """Raise the :class:`ControllerError` naming the first bad input and joint."""
        uses_ddy = self._law_id != 0 and not self._estimate_ddy
        for name, arr in zip(_INPUTS, x, strict=True):
            if name != "ddy" or uses_ddy:
                check_joint_array(name, arr, self.n_joints, t)
        raise ControllerError("inputs rejected by the compiled law", time=t)  # unreachable

    def _check_time(self, t: float) -> float:
        """``t`` as a float [s], checked against the previous sample."""
        try:
            tf = float(t)
        except (TypeError, ValueError) as exc:
            raise ControllerError(f"time {t!r} is not a number", time=math.nan) from exc
        if not math.isfinite(tf):
            raise ControllerError("time is not finite", time=tf)
        if self._t_last is not None:
            h = tf - self._t_last
            if h <= 0.0:
                raise ControllerError(f"time does not advance (previous sample at "
                                      f"{self._t_last:.6f} s)", time=tf)
            if abs(h - self.dt) > _DT_RTOL * self.dt:
                raise ControllerError(f"time advanced by {h:.9g} s, the configured sample "
                                      f"period is dt = {self.dt:.9g} s", time=tf)
        return tf

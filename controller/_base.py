"""Shared bookkeeping of the control laws: time checks, input checks, saturation (private)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller._checks import check_joint_array
from controller._law_kernels import G_ROWS
from controller.config import PIDConfig
from controller.errors import ControllerError

__all__ = ["Inputs", "LawBase"]

_DT_RTOL = 1e-6  # relative tolerance on the sample spacing t_k - t_{k-1} = dt
_ND, _F8 = np.ndarray, np.dtype(np.float64)


class Inputs:
    """Validated inputs of one sample, as ``(n,)`` float arrays in SI units."""

    __slots__ = ("ddy", "ddy_ref", "dy", "dy_ref", "t", "y", "y_ref")

    def __init__(self, t: float, y: NDArray[np.float64], dy: NDArray[np.float64],
                 ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
                 dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64]) -> None:
        self.t, self.y, self.dy, self.ddy = t, y, dy, ddy
        self.y_ref, self.dy_ref, self.ddy_ref = y_ref, dy_ref, ddy_ref

    @property
    def e(self) -> NDArray[np.float64]:
        """Tracking error e = y_ref - y [rad]."""
        return self.y_ref - self.y

    @property
    def de(self) -> NDArray[np.float64]:
        """Error rate ė = ẏ_ref - ẏ [rad/s]."""
        return self.dy_ref - self.dy


class LawBase:
    """Common part of the three laws: checks the call, saturates, keeps the integral.

    Subclasses set ``_uses_ddy`` (whether the measured ``ddy`` must be finite) and
    implement ``_law(inp) -> u`` (applied torque) and ``_reset_law()``.
    """

    _uses_ddy: bool = False
    _compiled: bool = False  # the subclass has a compiled _kernel_step

    def __init__(self, config: PIDConfig) -> None:
        self.config = config
        self.dt: float = config.dt
        self.n_joints: int = config.n_joints
        self._tau_max = np.asarray(config.tau_max, dtype=float)
        self._t_last: float | None = None
        self._integral = np.zeros(self.n_joints)  # ∫e dt [rad·s]
        self.u_last: NDArray[np.float64] = np.zeros(self.n_joints)
        self._G: NDArray[np.float64] | None = None  # gains of the compiled law, built lazily
        self._reset_law()

    # ------------------------------------------------------------------ interface
    def reset(self) -> None:
        """Forget all memory (integral, delayed samples, last time, last torque)."""
        self._t_last = None
        self._integral[:] = 0.0
        self.u_last = np.zeros(self.n_joints)
        self._reset_law()

    def step(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike, y_ref: ArrayLike,
             dy_ref: ArrayLike, ddy_ref: ArrayLike) -> NDArray[np.float64]:
        """Torque for sample time ``t`` [N·m]; see :class:`controller.JointController`.

        The compiled law (:mod:`controller._law_kernels`, the same numbers as
        :meth:`step_numpy`) when all six inputs are float64 arrays; :meth:`step_numpy`
        otherwise and whenever an input or the torque is not finite (it raises the error).
        """
        if (self._compiled and type(y) is _ND and type(dy) is _ND and type(ddy) is _ND
                and type(y_ref) is _ND and type(dy_ref) is _ND and type(ddy_ref) is _ND
                and y.dtype == _F8 and dy.dtype == _F8 and ddy.dtype == _F8
                and y_ref.dtype == _F8 and dy_ref.dtype == _F8 and ddy_ref.dtype == _F8):
            tf = self._check_time(t)
            if self._G is None:
                self._G = self._gain_matrix()
            u = self._kernel_step(y, dy, ddy, y_ref, dy_ref, ddy_ref)
            if u.size:
                self._t_last = tf
                self.u_last = u
                return u.copy()
        return self.step_numpy(t, y, dy, ddy, y_ref, dy_ref, ddy_ref)

    def step_numpy(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike,
                   y_ref: ArrayLike, dy_ref: ArrayLike, ddy_ref: ArrayLike
                   ) -> NDArray[np.float64]:
        """Torque for sample time ``t`` [N·m] (numpy reference of :meth:`step`)."""
        inp = self._check(t, y, dy, ddy, y_ref, dy_ref, ddy_ref)
        with np.errstate(over="ignore", invalid="ignore"):  # checked just below
            u = self._law(inp)
        bad = np.flatnonzero(~np.isfinite(u))
        if bad.size:  # only reachable through overflow of huge but finite inputs
            j = int(bad[0])
            raise ControllerError(f"torque u[{j + 1}] = {float(u[j])!r} is not finite",
                                  time=inp.t, joint=j + 1)
        self._t_last = inp.t
        self.u_last = u
        return u.copy()

    @property
    def integral(self) -> NDArray[np.float64]:
        """Current error integral ∫e dt per joint [rad·s] (a copy)."""
        return self._integral.copy()

    # ------------------------------------------------------------------ helpers
    def _gain_matrix(self) -> NDArray[np.float64]:
        """Gains ``G`` (8, n) of the compiled law (rows ``_law_kernels.G_ROWS``)."""
        G = np.zeros((8, self.n_joints))
        for i, name in enumerate(G_ROWS):
            v = getattr(self, f"_{name}", None)
            if v is not None:
                G[i] = v
        return G

    def _kernel_step(self, y: NDArray[np.float64], dy: NDArray[np.float64],
                     ddy: NDArray[np.float64], y_ref: NDArray[np.float64],
                     dy_ref: NDArray[np.float64], ddy_ref: NDArray[np.float64]
                     ) -> NDArray[np.float64]:  # pragma: no cover - set when _compiled
        raise NotImplementedError

    def _check_time(self, t: float) -> float:
        """``t`` as a float [s], checked against the previous sample (see :meth:`_check`)."""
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

    def _check(self, t: float, y: ArrayLike, dy: ArrayLike, ddy: ArrayLike,
               y_ref: ArrayLike, dy_ref: ArrayLike, ddy_ref: ArrayLike) -> Inputs:
        tf = self._check_time(t)
        n = self.n_joints
        names = ("y", "dy", "ddy", "y_ref", "dy_ref", "ddy_ref")
        arrs = []
        for name, v in zip(names, (y, dy, ddy, y_ref, dy_ref, ddy_ref), strict=True):
            arr = v if (isinstance(v, np.ndarray) and v.dtype == np.float64) else None
            if arr is None or arr.shape != (n,):
                arr = check_joint_array(name, v, n, tf, finite=False)
            arrs.append(arr)
        checked = arrs if self._uses_ddy else arrs[:2] + arrs[3:]
        if not np.isfinite(np.concatenate(checked)).all():  # one fast check, then locate
            for name, arr in zip(names, arrs, strict=True):
                if name != "ddy" or self._uses_ddy:
                    check_joint_array(name, arr, n, tf)
        return Inputs(tf, *arrs)

    def _saturate(self, u: NDArray[np.float64]) -> NDArray[np.float64]:
        """Clip to ±tau_max [N·m]."""
        return np.minimum(np.maximum(u, -self._tau_max), self._tau_max)

    def _update_integral(self, e: NDArray[np.float64],
                         torque_of: Callable[[NDArray[np.float64]], NDArray[np.float64]]
                         ) -> NDArray[np.float64]:
        """Advance ∫e by e·dt unless that winds up a saturated joint; return the torque.

        Conditional integration (anti-windup): on a joint whose unsaturated torque with the
        advanced integral exceeds its limit, the integral keeps its old value when the
        advance moved the torque further towards that limit.

        Parameters
        ----------
        e : (n,) ndarray [rad]
            Current error.
        torque_of : callable
            Unsaturated torque [N·m] as a function of the integral [rad·s].

        Returns
        -------
        u_unsat : (n,) ndarray [N·m]
            Unsaturated torque with the integral actually kept.
        """
        old = self._integral
        new = old + e * self.dt
        u_old, u_new = torque_of(old), torque_of(new)
        push = u_new - u_old
        winds_up = (np.abs(u_new) > self._tau_max) & (push * u_new > 0.0)
        self._integral = np.where(winds_up, old, new)
        return np.where(winds_up, u_old, u_new)

    def _reset_law(self) -> None:
        """Reset the subclass's own memory."""

    def _law(self, inp: Inputs) -> NDArray[np.float64]:  # pragma: no cover - abstract
        raise NotImplementedError

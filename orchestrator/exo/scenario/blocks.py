"""In-process blocks of a scenario: reference source, joint controller, sensor noise, push."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from controller.protocol import JointController
from orchestrator.cosim.component import PythonComponent

__all__ = [
    "ControllerBlock",
    "NoisySensor",
    "PushDisturbance",
    "ReferenceSource",
    "joint_names",
]


def joint_names(prefix: str, n: int) -> list[str]:
    """``["prefix[1]", …, "prefix[n]"]``."""
    return [f"{prefix}[{i}]" for i in range(1, n + 1)]


class ReferenceSource(PythonComponent):
    """Outputs ``q_ref[i]`` [rad], ``dq_ref[i]`` [rad/s], ``ddq_ref[i]`` [rad/s²] at each tick.

    Parameters
    ----------
    t0, h : float
        The master grid's start and step [s]; the arrays hold one row per tick.
    q, dq, ddq : (N+1, n) ndarray
        Reference on the grid; after the last row the last values are held.
    """

    def __init__(self, name: str, *, t0: float, h: float, q: NDArray[np.float64],
                 dq: NDArray[np.float64], ddq: NDArray[np.float64]) -> None:
        n = q.shape[1]
        super().__init__(name, inputs=[],
                         outputs=joint_names("q_ref", n) + joint_names("dq_ref", n)
                         + joint_names("ddq_ref", n))
        self._table = np.ascontiguousarray(np.hstack([q, dq, ddq]))
        self._t0, self._h, self._last = t0, h, len(q) - 1

    def step(self, t: float, h: float) -> None:
        k = min(round((t - self._t0) / self._h), self._last)
        self.outputs[:] = self._table[k]


class ControllerBlock(PythonComponent):
    """A :class:`controller.protocol.JointController` as a block.

    Inputs ``y[i]``, ``dy[i]``, ``ddy[i]`` (measured) and ``y_ref[i]``, ``dy_ref[i]``,
    ``ddy_ref[i]``; outputs ``u[i]`` [N·m], computed from the inputs of the same tick and
    held over the step (a sampled controller with zero-order hold).
    """

    def __init__(self, name: str, law: JointController) -> None:
        n = law.n_joints
        super().__init__(name, inputs=joint_names("y", n) + joint_names("dy", n)
                         + joint_names("ddy", n) + joint_names("y_ref", n)
                         + joint_names("dy_ref", n) + joint_names("ddy_ref", n),
                         outputs=joint_names("u", n))
        self.law = law
        x = self.inputs
        self._views = tuple(x[j * n:(j + 1) * n] for j in range(6))

    def initialize(self) -> None:
        self.law.reset()

    def step(self, t: float, h: float) -> None:
        y, dy, ddy, yr, dyr, ddyr = self._views
        self.outputs[:] = self.law.step(t, y, dy, ddy, yr, dyr, ddyr)


class NoisySensor(PythonComponent):
    """Adds seeded Gaussian noise to measured signals: ``out[j] = in[j] + σ_j·N(0, 1)``.

    Parameters
    ----------
    names : sequence of str
        Signal names; the inputs carry these names, the outputs ``m_<name>`` (measured).
    sigma : sequence of float
        Standard deviation per signal (in its unit).
    seed : int
        Seed of ``numpy.random.default_rng``; the same seed gives the same noise.
    """

    def __init__(self, name: str, *, names: Sequence[str], sigma: Sequence[float],
                 seed: int) -> None:
        super().__init__(name, inputs=list(names), outputs=[f"m_{n}" for n in names])
        self.sigma = np.asarray(sigma, dtype=float)
        self.seed = seed
        self._rng = np.random.default_rng(seed)

    def initialize(self) -> None:
        self._rng = np.random.default_rng(self.seed)

    def step(self, t: float, h: float) -> None:
        self.outputs[:] = self.inputs + self.sigma * self._rng.standard_normal(len(self.sigma))


class PushDisturbance(PythonComponent):
    """A rectangular force pulse ``F[1..3]`` [N] on ``[t_push, t_push + duration)``."""

    def __init__(self, name: str, *, force: float, direction: Sequence[float], t_push: float,
                 duration: float) -> None:
        super().__init__(name, inputs=[], outputs=["F[1]", "F[2]", "F[3]"])
        self._f = force * np.asarray(direction, dtype=float)
        self._on, self._off = t_push, t_push + duration

    def step(self, t: float, h: float) -> None:
        self.outputs[:] = self._f if self._on <= t < self._off else 0.0

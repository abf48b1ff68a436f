"""Joint references on the master's grid: from the gait planner or from a CSV file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from confcheck import ConfigError
from orchestrator.cosim.recording import read_csv

__all__ = ["Reference", "grid", "reference_from_csv", "resample"]

Reference = tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64],
                  NDArray[np.float64]]
"""``(t, q, dq, ddq)``: times (N,) [s] and (N, n) angles [rad], rates [rad/s], accelerations
[rad/s²]."""


def grid(t0: float, h: float, n_steps: int) -> NDArray[np.float64]:
    """Communication points ``t0 + k·h``, k = 0..n_steps [s]."""
    return t0 + np.arange(n_steps + 1) * h


def resample(t_src: NDArray[np.float64], values: NDArray[np.float64],
             t: NDArray[np.float64]) -> NDArray[np.float64]:
    """Linear interpolation of (M, n) samples onto times ``t``, holding the end values.

    Exact where ``t`` coincides with a source sample (the planner's grid equals the master's
    when ``gait.dt == master.step``).
    """
    idx = np.clip(np.searchsorted(t_src, t, side="right") - 1, 0, len(t_src) - 1)
    nxt = np.minimum(idx + 1, len(t_src) - 1)
    span = t_src[nxt] - t_src[idx]
    w = np.where(span > 0, (t - t_src[idx]) / np.where(span > 0, span, 1.0), 0.0)
    w = np.clip(w, 0.0, 1.0)[:, None]
    exact = np.isclose(t, t_src[idx], rtol=0.0, atol=1e-12)[:, None]
    out = values[idx] * (1.0 - w) + values[nxt] * w
    return np.where(exact, values[idx], out)


def reference_from_csv(path: Path, n_joints: int,
                       t_grid: NDArray[np.float64] | None = None) -> Reference:
    """Read a reference CSV: ``time`` [s], ``q[i]`` [rad], optional ``dq[i]``, ``ddq[i]``.

    Positions are interpolated by a cubic spline (not-a-knot) through the samples; missing
    derivative columns are the spline's derivatives, given ones are interpolated linearly.
    Outside the file's time span the end values are held.

    Parameters
    ----------
    path : pathlib.Path
    n_joints : int
    t_grid : (N,) ndarray, optional
        Times to evaluate at [s]; default the file's own sample times.

    Raises
    ------
    OSError
        The file cannot be read.
    ConfigError
        A column is missing, times do not increase, or a value is not finite.
    """
    try:
        data = read_csv(path)
    except FileNotFoundError:
        raise FileNotFoundError(f"reference file {str(path)!r} does not exist") from None
    except ValueError as exc:
        raise ConfigError("reference.csv", str(exc)) from None
    names = data.dtype.names or ()
    need = ["time"] + [f"q[{i}]" for i in range(1, n_joints + 1)]
    missing = [c for c in need if c not in names]
    if missing:
        raise ConfigError("reference.csv", f"{path}: missing column(s) {', '.join(missing)}")
    t = data["time"]
    if len(t) < 4 or not np.all(np.diff(t) > 0):
        raise ConfigError("reference.csv", f"{path}: need >= 4 rows with increasing time")
    if not all(np.isfinite(data[c]).all() for c in names):
        raise ConfigError("reference.csv", f"{path}: non-finite values")
    q = np.column_stack([data[f"q[{i}]"] for i in range(1, n_joints + 1)])
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(t, q, axis=0)
    tg = t if t_grid is None else np.asarray(t_grid, dtype=float)
    te = np.clip(tg, t[0], t[-1])

    def column(prefix: str, order: int) -> NDArray[np.float64]:
        cols = [f"{prefix}[{i}]" for i in range(1, n_joints + 1)]
        if all(c in names for c in cols):
            return resample(t, np.column_stack([data[c] for c in cols]), te)
        return spline(te, order)

    return tg, spline(te), column("dq", 1), column("ddq", 2)


def on_grid(ref: Reference, t: NDArray[np.float64]) -> Reference:
    """The reference resampled onto the master grid ``t``."""
    t_src, q, dq, ddq = ref
    return t, resample(t_src, q, t), resample(t_src, dq, t), resample(t_src, ddq, t)

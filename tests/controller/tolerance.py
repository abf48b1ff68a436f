"""Tolerances of the kernel tests: one step of a compiled kernel against its numpy oracle."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

__all__ = ["EPS", "RNG_SEED", "RTOL", "assert_close", "assert_matmul_close"]

RNG_SEED = 20261217
RTOL = 1e-12
"""Tolerance of one step of a kernel against its numpy reference [-], relative to
``max(1, ‖x‖∞)`` of the compared array."""
EPS = np.finfo(float).eps


def assert_close(a, b, what: object = "", rtol: float = RTOL) -> None:
    """``a`` equals ``b`` within ``rtol · max(1, ‖b‖∞)`` everywhere (same shape, same
    non-finite entries); a failure names ``what`` and the largest deviation, in one line."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (what, a.shape, b.shape)
    fin = np.isfinite(b)
    assert np.array_equal(np.isfinite(a), fin) and np.array_equal(a[~fin], b[~fin]), what
    if not fin.any():
        return
    scale = max(1.0, float(np.max(np.abs(b[fin]))))
    dev = float(np.max(np.abs(a[fin] - b[fin])))
    assert dev <= rtol * scale, f"{what}: deviation {dev:.3g} > {rtol:g} x {scale:.3g}"


def assert_matmul_close(got, A, B) -> None:
    """``got`` is ``A @ B`` to the rounding bound of an n-term dot product in any order:
    ``|got - exact| ≤ 2·n·eps·(|A|·|B|)`` with the exact product in rational arithmetic
    (the bound holds for every summation order and with or without fused multiply-adds)."""
    A, B = np.atleast_2d(A), np.asarray(B)
    B2 = B if B.ndim == 2 else B[:, None]
    exact = np.array([[float(sum(Fraction(float(A[i, m])) * Fraction(float(B2[m, j]))
                                 for m in range(A.shape[1])))
                       for j in range(B2.shape[1])] for i in range(A.shape[0])])
    bound = 2 * A.shape[1] * EPS * (np.abs(A) @ np.abs(B2))
    got2 = np.asarray(got).reshape(exact.shape)
    assert np.all(np.abs(got2 - exact) <= bound), np.max(np.abs(got2 - exact) - bound)

"""numba helpers of the compiled kernels (private): ``njit`` with a disk cache, and ``fma``.

The kernels are the controller's only implementation of its laws and stabiliser. They were
written from numpy forms (now the test oracles in ``tests/``) operation by operation, so
that they give the same numbers (a walk is chaotic: a difference
of one unit in the last place of the CoM estimate changes the joint angles by ~0.1 rad after
12 s). Elementwise numpy arithmetic is IEEE arithmetic, the same in numba (no ``fastmath``,
so LLVM fuses no multiply-add by itself). The products that numpy hands to OpenBLAS are
rounded as its kernels round them; the sums here follow OpenBLAS's *Haswell* kernels, which
accumulate with fused multiply-adds in an order fixed per routine. :func:`fma` (LLVM's
``llvm.fma.f64``, one rounding) lets a kernel write the same sums:

- ``A @ B`` (gemm): ``c_ij = fma(a_i2, b_2j, fma(a_i1, b_1j, fma(a_i0, b_0j, 0)))``;
- ``A @ x`` (gemv, 3 × 3): ``y_i = 0 + fma(a_i2, x_2, fma(a_i0, x_0, a_i1 x_1))``;
- ``np.dot(u, v)`` (ddot, 2 entries): ``u_0 v_0 + u_1 v_1`` (no fusion);
- ``np.einsum("nij,nj->ni")`` over 3 entries (numpy's SSE2 loop, two lanes):
  ``0 + ((0 + p_0 + p_2) + (0 + p_1 + 0))``.

Where numpy runs the Haswell kernels, a kernel and its numpy oracle (kept in ``tests/``)
agree bit for bit. Under another kernel (SkylakeX …) or with numba compiling for another
CPU they differ in the last bits; ``tests/controller/stabilizer/test_kernels.py`` and
``tests/controller/test_law_kernel.py`` check every kernel against its oracle to 1e-12 per
step, which holds on any CPU.
"""

from __future__ import annotations

from typing import Any

import numba
from llvmlite import ir
from numba import types
from numba.extending import intrinsic

__all__ = ["fma", "njit"]


def njit(*args: Any, **kwargs: Any) -> Any:
    """``numba.njit`` with ``cache=True`` (compiled once per machine, then loaded from
    ``__pycache__``), no ``fastmath`` (IEEE results, see the module docstring) and numpy's
    error model (a float division by zero gives inf/NaN as in numpy, not an exception)."""
    # numba keys its cache on the text of the file that defines each kernel, not on these
    # options: after changing them, delete the kernels' *.nbi / *.nbc files in __pycache__
    kwargs.setdefault("cache", True)
    kwargs.setdefault("error_model", "numpy")
    return numba.njit(*args, **kwargs)


@intrinsic
def fma(typingctx: Any, a: Any, b: Any, c: Any) -> Any:
    """``a * b + c`` with one rounding (float64) [same unit as ``c``]."""
    if not all(x == types.float64 for x in (a, b, c)):
        return None
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        d = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(fn, args)

    return sig, codegen

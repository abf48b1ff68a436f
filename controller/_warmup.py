"""Compile (or load from numba's cache) every kernel of the controller once (private).

A kernel is compiled at its first call; on a fresh machine that takes a minute or more,
later processes load it from the cache in about a second. :func:`warm_up` makes those first
calls with throw-away inputs of the production types, so that the cost is paid at a chosen
moment (the test session's start) instead of in the first step of some run.
"""

from __future__ import annotations

import numpy as np

__all__ = ["warm_up"]


def warm_up() -> None:
    """Call each compiled kernel once (results discarded)."""
    from controller.factory import KINDS, make_controller
    from controller.stabilizer import _kernels as K
    from controller.stabilizer.estimator import ComEstimator
    from plant_fmu.params import ExoParams

    z = np.zeros(10)
    for law in KINDS:
        make_controller(law, dt=1e-3).step(0.0, z, z, z, z, z, z)
    z3 = np.zeros(3)
    ComEstimator(ExoParams()).estimate(z, z3, (z3, z3.copy()), (1.0, 1.0))
    K.reanchor_ik(z3, np.zeros(2), z3, z3, z3, np.zeros((2, 2)), np.zeros((2, 3)), 0.4, 0.4, z,
                  0.2, np.zeros(10))
    cf = np.ones(K.C_WIDTH)
    K.stabilizer_step(0, z, z3, 1.0, 1.0, np.zeros(2), np.zeros(2), np.zeros((1, K.T_WIDTH)),
                      cf, np.zeros(K.I_WIDTH, dtype=np.int64), np.zeros(K.S_WIDTH),
                      np.zeros((15, 4, 4)), np.zeros(K.O_WIDTH))

"""The compiled control laws against the numpy form of their equations, to a stated
tolerance, on random inputs (``tests/controller/reference_laws.py``).

Elementwise IEEE arithmetic with no BLAS: on every CPU tested the two agree bit for bit,
but only ``RTOL = 1e-12`` relative to ``max(1, ‖x‖∞)`` is asserted, which holds on any CPU.
"""

from __future__ import annotations

import numpy as np
import pytest

from controller.errors import ControllerError
from controller.factory import make_config, make_controller
from plant_fmu.params import ExoParams
from tests.controller.reference_laws import ReferenceLaw
from tests.controller.tolerance import RNG_SEED, assert_close

LAW_CASES = [("pid", 1, False, 0.0)] + [
    (law, m, est, win) for law in ("tde-ipid", "tde-ipidesmc") for m in (1, 3)
    for est in (False, True) for win in (0.0, 0.004)]


@pytest.mark.parametrize(("law", "eps_steps", "estimate_ddy", "tde_window"), LAW_CASES)
def test_law_kernel_equals_the_numpy_equations(law, eps_steps, estimate_ddy, tde_window):
    """Each control law's compiled step equals the numpy form of its equations
    (``tests/controller/reference_laws.py``) within RTOL (torque, integral, F̂, sliding
    variable), with the measured and the differenced acceleration, with and without a
    4-sample estimate window, over random samples that saturate the torque and trigger
    the anti-windup."""
    ov: dict = {}
    if law != "pid":
        ov.update(eps_steps=eps_steps, estimate_ddy=estimate_ddy, tde_window=tde_window)
    fast = make_controller(law, dt=1e-3, overrides=ov, params=ExoParams())
    slow = ReferenceLaw(make_config(law, dt=1e-3, overrides=ov, params=ExoParams()))
    rng = np.random.default_rng(RNG_SEED + eps_steps)
    scale = np.array([[0.05], [1.0], [50.0], [0.05], [1.0], [50.0]])
    tau_max = slow.tau_max
    saturated = 0
    for k in range(3000):
        x = rng.standard_normal((6, 10)) * scale * (20.0 if k % 300 < 20 else 1.0)
        u = fast.step(k * 1e-3, *x)
        u0 = slow.step(*x)
        assert_close(u, u0, (k, "tau"))
        saturated += int(np.any(np.abs(u0) == tau_max))
        assert_close(fast.integral, slow.integral, (k, "integral"))
        if law != "pid":
            assert_close(fast.F_hat, slow.F_hat, (k, "F_hat"))
        if law == "tde-ipidesmc":
            assert_close(fast.s, slow.s, (k, "s"))
    assert saturated > 50  # saturation (and so the anti-windup) was exercised


def test_law_errors_name_the_input_and_keep_the_memory():
    """A non-finite input or an input of the wrong shape raises a ControllerError naming
    the input and joint, and leaves the memory as it was (the next good sample gives the
    torque of a law that never saw the bad one); lists (not float64 arrays) work."""
    law = make_controller("tde-ipidesmc", dt=1e-3)
    twin = make_controller("tde-ipidesmc", dt=1e-3)
    z = np.zeros(10)
    bad = z.copy()
    bad[3] = np.nan
    with pytest.raises(ControllerError, match=r"dy\[4\]") as info:
        law.step(0.0, z, bad, z, z, z, z)
    assert info.value.joint == 4
    with pytest.raises(ControllerError, match="shape"):
        law.step(0.0, z, z, z, z, z, np.zeros(9))
    with pytest.raises(ControllerError, match="shape"):
        law.step(0.0, z, z, z, z, z, np.zeros((10, 1)))
    u = law.step(0.0, [0.0] * 10, z, z, [0.01] * 10, z, z)
    assert np.array_equal(u, twin.step(0.0, z, z, z, np.full(10, 0.01), z, z))

"""The walking tuning's nominal inertia against the coupled TDE stability condition."""

from __future__ import annotations

import numpy as np
import pytest

from controller.factory import make_config
from controller.stabilizer.tuning import load_walking_tuning, walking_overrides
from plant_fmu.plant import ExoPlant


def _max_eig(mbar: np.ndarray, n: int, seed: int) -> float:
    plant = ExoPlant()
    s = plant._skel  # test-only access to DART's mass matrix
    idx = plant.model.dof_index
    par = plant.params
    rng = np.random.default_rng(seed)
    worst = 0.0
    for _ in range(n):
        pos = s.getPositions()
        pos[idx] = rng.uniform(par.q_min, par.q_max)
        s.setPositions(pos)
        Minv = np.linalg.inv(s.getMassMatrix())[np.ix_(idx, idx)]
        worst = max(worst, float(np.linalg.eigvals(np.diag(mbar) @ Minv).real.max()))
    return worst


def test_walking_mbar_meets_the_coupled_condition_and_default_does_not():
    """On postures not used to size it, max eig(Mbar·M⁻¹) of the walking Mbar stays below
    1.1 (bound 2); the default per-joint α of tuning.toml exceeds the bound 2."""
    mbar = np.asarray(load_walking_tuning()["Mbar"])
    assert _max_eig(mbar, 150, seed=123) < 1.1
    default = 1.0 / np.asarray(make_config("tde-ipid", dt=1e-3).alpha)
    assert _max_eig(default, 60, seed=123) > 2.0


@pytest.mark.parametrize("kind", ["pid", "tde-ipid", "tde-ipidesmc"])
def test_walking_overrides_follow_one_procedure(kind):
    """Every law gets alpha = 1/Mbar; PID's torque gains are Mbar times the model-free laws'
    error-dynamics gains (same polynomial)."""
    mbar = np.asarray(load_walking_tuning()["Mbar"])
    ov = walking_overrides(kind)
    ref = walking_overrides("tde-ipid")
    assert np.allclose(ov["alpha"], 1.0 / mbar)
    scale = mbar if kind == "pid" else np.ones(10)
    for key in ("Kp", "Ki", "Kd"):
        assert np.allclose(ov[key], scale * np.asarray(ref[key]))
    cfg = make_config(kind, dt=1e-3, overrides=ov)
    assert cfg.n_joints == 10


def test_error_gains_have_the_documented_poles():
    """s³ + Kd s² + Kp s + Ki built by error_gains(λ, μ, λᵢ) has the roots -λ, -μ, -λᵢ."""
    from controller.stabilizer.tuning import error_gains
    Kp, Ki, Kd = error_gains(200.0, 10.0, 2.0)
    roots = np.sort(np.roots([1.0, Kd, Kp, Ki]).real)
    assert np.allclose(roots, [-200.0, -10.0, -2.0], rtol=1e-9)


def test_esmc_layer_has_the_ipid_fast_and_slow_poles():
    """Inside the ESMC boundary layer (p + c)(p + (E+η)/Δ): c = μ and (E+η)/Δ = λ."""
    t = load_walking_tuning()
    ov = walking_overrides("tde-ipidesmc")
    K = np.asarray(ov["E"]) + np.asarray(ov["eta"])
    assert np.allclose(ov["c"], t["slow_pole"])
    assert np.allclose(K / np.asarray(ov["delta"]), t["bandwidth"])

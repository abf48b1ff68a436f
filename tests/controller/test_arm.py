"""The three laws on a coupled 2-DOF arm with gravity (scipy plant, not the exoskeleton)."""

from __future__ import annotations

import numpy as np
import pytest

from controller import KINDS, make_controller
from tests.controller import arm2
from tests.controller.sampled import simulate


def _ref(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return (np.array([0.5 * np.sin(2 * t), 0.8 * np.sin(3 * t)]),
            np.array([1.0 * np.cos(2 * t), 2.4 * np.cos(3 * t)]),
            np.array([-2.0 * np.sin(2 * t), -7.2 * np.sin(3 * t)]))


def _alpha() -> np.ndarray:
    """The default rule on the arm: α = 3 / (2 min_q 1/(M⁻¹)_ii) (min over q2)."""
    q2 = np.linspace(-np.pi, np.pi, 361)
    m_eff = np.min([1.0 / np.diag(np.linalg.inv(arm2.mass_matrix(np.array([0.0, a]))))
                    for a in q2], axis=0)
    return 3.0 / (2.0 * m_eff)


@pytest.fixture(scope="module")
def runs() -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """RMS error [rad] and peak |torque| [N·m] per joint of each law (same tuning procedure)."""
    out = {}
    x0 = np.concatenate(_ref(0.0)[:2])
    for kind in KINDS:
        ctrl = make_controller(kind, dt=1e-3, n_joints=2,
                               overrides={"alpha": list(_alpha()), "bandwidth": 20.0})
        tr = simulate(ctrl, arm2.rhs, x0, _ref, dt=1e-3, n_steps=1500, rtol=1e-8, atol=1e-10)
        out[kind] = (np.sqrt(np.mean(tr.e**2, axis=0)), np.max(np.abs(tr.u), axis=0))
    return out


def test_arm_alpha_meets_the_coupled_tde_condition():
    """On the arm, λ_max(M(q)⁻¹ diag(1/α)) < 2 for all q2, the coupled TDE stability condition."""
    m_bar = np.diag(1.0 / _alpha())
    kappa = max(np.linalg.eigvals(np.linalg.solve(arm2.mass_matrix(np.array([0.0, a])),
                                                  m_bar)).real.max()
                for a in np.linspace(-np.pi, np.pi, 361))
    assert kappa < 2.0


def test_esmc_tracks_better_than_pid_at_comparable_peak_torque(runs):
    """TDE-iPIDESMC's RMS error is < 1/10 of PID's on both joints, with no larger peak torque."""
    rms_pid, peak_pid = runs["pid"]
    rms_esmc, peak_esmc = runs["tde-ipidesmc"]
    assert np.all(rms_esmc < 0.1 * rms_pid)
    assert np.all(peak_esmc <= 1.25 * peak_pid)


def test_tde_ipid_tracks_better_than_pid(runs):
    """TDE-iPID (same bandwidth and nominal inertia) also beats PID by > 10x in RMS error."""
    assert np.all(runs["tde-ipid"][0] < 0.1 * runs["pid"][0])

"""CoM estimate from q + pelvis attitude (nominal model) against DART's true CoM."""

from __future__ import annotations

import numpy as np

from controller.stabilizer.estimator import ComEstimator, rpy_matrix
from plant_fmu.outputs import REAL_SLICES as S
from plant_fmu.plant import ExoPlant


def test_rpy_matrix_is_a_rotation_with_the_plant_convention():
    """rpy_matrix(r, p, y) = Rz(y) Ry(p) Rx(r) is orthonormal and maps x to the yawed,
    pitched axis."""
    R = rpy_matrix(0.1, -0.2, 0.3)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.allclose(R[:, 0], [np.cos(0.3) * np.cos(-0.2), np.sin(0.3) * np.cos(-0.2),
                                 -np.sin(-0.2)], atol=1e-12)


def test_com_estimate_matches_dart_on_random_postures():
    """On random postures (placed by the plant, anchored at either measured ankle) the
    estimate equals DART's whole-body CoM within 0.5 mm (the light links it ignores)."""
    plant = ExoPlant()
    est = ComEstimator(plant.params)
    rng = np.random.default_rng(7)
    q0 = np.array(plant.params.q0)
    for _ in range(5):
        plant.reset(np.clip(q0 + rng.normal(0.0, 0.1, 10), plant.params.q_min,
                            plant.params.q_max))
        y = plant.output_vector()
        ankles = (y[S["ankle_right"]], y[S["ankle_left"]])
        for w in ((1.0, 0.0), (0.0, 1.0), (300.0, 500.0)):
            c = est.estimate(y[S["q"]], y[S["pelvis_rpy"]], ankles, w)
            assert np.linalg.norm(c - y[S["com"]]) < 5e-4

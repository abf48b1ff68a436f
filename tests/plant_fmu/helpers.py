"""Shared helpers of the plant tests: the joint PD that holds a posture (written here, not
in the package, so that the plant is tested against a controller it does not provide)."""

import numpy as np

from plant_fmu.plant import ExoPlant

KP = 1e4  # [N·m/rad]
KD = 100.0  # [N·m·s/rad]


def hold(plant: ExoPlant, q_ref: np.ndarray, seconds: float, h: float = 1e-3,
         every: int = 0) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Run ``seconds`` of a joint PD on ``q_ref`` [rad] at step ``h`` [s].

    Returns ``(t, y, flags)`` copies every ``every`` steps (none when 0).
    """
    samples = []
    n = int(round(seconds / h))
    for k in range(n):
        y = plant.output_vector()
        plant.set_torques(KP * (q_ref - y[0:10]) - KD * y[10:20])
        plant.advance(h)
        if every and (k + 1) % every == 0:
            samples.append((plant.time, plant.output_vector().copy(),
                            plant.output_flags().copy()))
    return samples

"""Fixtures of the walking tests: claims about a chaotic walk rerun under perturbations.

A walk is chaotic: a different BLAS kernel or CPU changes the last bits of the first
steps, and twelve seconds later the RMS figures differ in their second digit. A claim
about a walk ("every law lands all 12 swings", "TDE-iPIDESMC's error is below
TDE-iPID's") is therefore asserted on the nominal walk *and* on walks whose initial joint
angles are perturbed by about 1e-12 rad (``[plant] q0_perturbation``), which move the
figures as much as another machine does (docs/development.md, "Tests that hold on any
CPU"). The thresholds are set outside the spread measured over these variants and over
OPENBLAS_CORETYPE = Haswell / SkylakeX.
"""

from __future__ import annotations

import pytest

PERTURBATIONS = (0.0, 1e-12, -1e-12, 3e-12)
"""``plant.q0_perturbation`` variants [rad]: the nominal walk and three perturbed ones."""


@pytest.fixture(params=PERTURBATIONS, ids=lambda d: f"q0{d:+.0e}" if d else "nominal")
def q0_perturbation(request: pytest.FixtureRequest) -> float:
    """A claim's walk under each of :data:`PERTURBATIONS` [rad] (the test runs once per
    variant)."""
    return float(request.param)


def perturbed_plant(fmu: object, q0_perturbation: float, actuators: str) -> str:
    """A ``[plant]`` table (TOML text) for ``fmu`` with ``q0_perturbation`` [rad] on the
    actuator preset ``actuators``."""
    return (f'[plant]\nfmu = "{fmu}"\nactuators = "{actuators}"\n'
            f'q0_perturbation = {q0_perturbation!r}\n')

"""The training set ``exocosim tune`` tunes on and the held-out set ``compare --heldout`` tests on.

Each case is a patch of dotted scenario keys applied over a base scenario document (the
default walk, or ``--config``). The two sets share the walk length and the measurement-noise
level and differ in every condition: payload, push direction, stair height, wearer
(:func:`check_disjoint` makes that executable). Walks are short (4 steps, 2 stairs) so that a
candidate costs a few walks, not minutes.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping, Sequence
from typing import Any

from orchestrator.cosim.sweep.paths import set_path

__all__ = [
    "HELDOUT",
    "HELDOUT_SEEDS",
    "NOISE",
    "TRAINING",
    "TRAINING_SEED",
    "case_documents",
    "check_disjoint",
    "condition_key",
]

NOISE: dict[str, float] = {"disturbance.noise_q": 1e-4,     # [rad] std of measured angles
                           "disturbance.noise_ddq": 0.5}    # [rad/s²] std of accelerations
"""Measurement noise of every training and held-out walk (the seed varies)."""

TRAINING_SEED = 1
"""Noise seed of every training walk (fixed: a candidate's cost is repeatable)."""

HELDOUT_SEEDS: tuple[int, ...] = (101, 102, 103, 104, 105)
"""Noise seeds of the held-out walks (none is the training seed)."""

_WALK: dict[str, Any] = {"gait.steps": 4}
_STAIRS: dict[str, Any] = {"plant.terrain": "stairs", "gait.stair_count": 2}

TRAINING: dict[str, dict[str, Any]] = {
    "nominal": {**_WALK},
    "payload-20kg": {**_WALK, "plant.parameters.payload_mass": 20.0},          # [kg]
    "push-lateral": {**_WALK, "disturbance.push_force": 100.0,                 # [N]
                     "disturbance.push_direction": [0.0, 1.0, 0.0],
                     "disturbance.push_time": 3.17,      # [s] mid 2nd single support
                     "disturbance.push_duration": 0.1},  # [s]
    "stairs-0.10m": {**_STAIRS, "gait.stair_rise": 0.10},                      # [m]
}
"""Training cases (name → dotted-key patch)."""

HELDOUT: dict[str, dict[str, Any]] = {
    "payload-10kg": {**_WALK, "plant.parameters.payload_mass": 10.0},          # [kg]
    "push-forward": {**_WALK, "disturbance.push_force": 100.0,                 # [N]
                     "disturbance.push_direction": [1.0, 0.0, 0.0],
                     "disturbance.push_time": 4.77,      # [s] mid 3rd single support
                     "disturbance.push_duration": 0.1},  # [s]
    "stairs-0.15m": {**_STAIRS, "gait.stair_rise": 0.15,                       # [m]
                     "gait.z_h": 0.78},  # [m] the default hip height cannot reach 0.15 m
    "wearer-90kg": {**_WALK, "plant.parameters.body_mass": 90.0,               # [kg]
                    "plant.parameters.body_height": 1.80},                     # [m]
}
"""Held-out cases (name → dotted-key patch); none equals a training case."""


def case_documents(base: Mapping[str, Any], cases: Mapping[str, Mapping[str, Any]],
                   seed: int) -> dict[str, dict[str, Any]]:
    """Scenario documents ``name → base + noise(seed) + case patch`` (figures off).

    Parameters
    ----------
    base : mapping
        The base scenario document (``{}`` = the default walk).
    cases : mapping
        Name → dotted-key patch (:data:`TRAINING`, :data:`HELDOUT`).
    seed : int
        Measurement-noise seed.
    """
    out = {}
    for name, patch in cases.items():
        doc = copy.deepcopy(dict(base))
        for path, value in {**NOISE, "disturbance.seed": seed, **patch,
                            "output.figures": False}.items():
            set_path(doc, path, copy.deepcopy(value))
        out[name] = doc
    return out


def condition_key(doc: Mapping[str, Any]) -> str:
    """Canonical JSON of a case's conditions: the document without noise seed, output and
    controller (what makes two walks the same test)."""
    d = copy.deepcopy(dict(doc))
    d.pop("output", None)
    d.pop("controller", None)
    d.get("disturbance", {}).pop("seed", None)
    return json.dumps(d, sort_keys=True, separators=(",", ":"))


def check_disjoint(training: Sequence[Mapping[str, Any]],
                   heldout: Sequence[Mapping[str, Any]]) -> None:
    """Raise ``ValueError`` if a held-out walk has the same conditions as a training walk."""
    seen = {condition_key(d) for d in training}
    for d in heldout:
        if condition_key(d) in seen:
            raise ValueError(f"held-out scenario equals a training scenario: {condition_key(d)}")

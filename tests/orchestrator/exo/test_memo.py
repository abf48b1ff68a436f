"""The plans and walking references a process reuses (:mod:`orchestrator.exo.scenario.memo`)
are bit for bit the ones the planner computes, and every caller gets its own copy."""

from __future__ import annotations

import dataclasses

import numpy as np

from controller.gait.planner import plan_gait
from controller.stabilizer.reference import walking_reference
from orchestrator.exo.scenario import load_scenario, memo
from plant_fmu.params import ExoParams


def arrays(obj: object) -> dict[str, bytes]:
    """The bytes of every array field of a plan or walking reference."""
    return {f.name: getattr(obj, f.name).tobytes() for f in dataclasses.fields(obj)
            if isinstance(getattr(obj, f.name), np.ndarray)}


def test_reused_plan_and_reference_are_the_computed_ones() -> None:
    """A second call with equal arguments returns the direct computation's arrays exactly,
    in a new object; writing into one copy leaves the next untouched."""
    memo.clear()
    sc = load_scenario(None, {"gait": {"steps": 2}})
    params, cfg = ExoParams(), sc.extras["stabilizer"]
    plan = plan_gait(sc.gait, params)
    ref = walking_reference(plan, params, cfg)
    first = memo.plan_gait(sc.gait, params)
    first.q[:] = 0.0
    again = memo.plan_gait(sc.gait, params)
    assert again is not first and arrays(again) == arrays(plan) != arrays(first)
    first_ref = memo.walking_reference(again, params, cfg)
    first_ref.q[:] = 0.0
    assert arrays(memo.walking_reference(again, params, cfg)) == arrays(ref)


def test_other_arguments_are_computed_anew() -> None:
    """Another gait (one more step) is planned, not taken from the stored one; more distinct
    arguments than MAX_ENTRIES all still give their own plan."""
    memo.clear()
    params = ExoParams()
    gaits = [load_scenario(None, {"gait": {"steps": n}}).gait
             for n in range(1, memo.MAX_ENTRIES + 3)]
    for gait in gaits + gaits[:2]:
        assert arrays(memo.plan_gait(gait, params)) == arrays(plan_gait(gait, params))

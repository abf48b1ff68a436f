"""The last few gait plans and walking references of this process, reused by later runs.

A sweep over disturbances, seeds or controller gains plans the same gait in every run of a
worker: :func:`plan_gait` (≈ 0.1 s) and :func:`walking_reference` (≈ 0.15 s, the preview
control's loop) are pure functions of frozen configurations, so a later run with the same
arguments gets a deep copy of the first result instead of computing it again. The key is
the SHA-256 of the arguments' pickle (bit-exact: ``-0.0`` and ``0.0`` are different keys, unlike ``==``),
so a hit returns the very numbers a new computation would. Each caller gets its own copy:
nothing it does to the arrays reaches the stored result or another run.
"""

from __future__ import annotations

import copy
import hashlib
import pickle
from collections import OrderedDict
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from controller.gait.planner import GaitConfig, GaitPlan
    from controller.stabilizer.config import StabilizerConfig
    from controller.stabilizer.reference import WalkingReference
    from plant_fmu.params import ExoParams

__all__ = ["MAX_ENTRIES", "clear", "plan_gait", "walking_reference"]

MAX_ENTRIES = 4
"""Results kept per function (least recently used dropped first) [-]."""

T = TypeVar("T")
_STORE: dict[str, OrderedDict[bytes, Any]] = {}


def _memoized(fn: Callable[..., T], *args: Any) -> T:
    """``deepcopy(fn(*args))``, computed once per distinct ``pickle.dumps(args)`` (its
    SHA-256 is the key: a plan's arrays pickle to megabytes)."""
    store = _STORE.setdefault(f"{fn.__module__}.{fn.__qualname__}", OrderedDict())
    key = hashlib.sha256(pickle.dumps(args, protocol=pickle.HIGHEST_PROTOCOL)).digest()
    if key in store:
        store.move_to_end(key)
    else:
        store[key] = fn(*args)
        while len(store) > MAX_ENTRIES:
            store.popitem(last=False)
    return copy.deepcopy(store[key])


def plan_gait(config: GaitConfig, params: ExoParams) -> GaitPlan:
    """:func:`controller.gait.planner.plan_gait`, reused for equal arguments."""
    from controller.gait import planner

    return _memoized(planner.plan_gait, config, params)


def walking_reference(plan: GaitPlan, params: ExoParams,
                      config: StabilizerConfig) -> WalkingReference:
    """:func:`controller.stabilizer.reference.walking_reference`, reused for equal
    arguments."""
    from controller.stabilizer import reference

    return _memoized(reference.walking_reference, plan, params, config)


def clear() -> None:
    """Forget every stored result."""
    _STORE.clear()

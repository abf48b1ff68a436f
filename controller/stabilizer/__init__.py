"""ZMP/CoM stability compensation for walking (the "stabiliser"), the same for all laws.

Pure Python on the nominal model (:mod:`plant_fmu.params`, :mod:`plant_fmu.kinematics`);
it never touches DART state.

Public API
----------
- :class:`StabilizerConfig` — the ``[stabilizer]`` table (frozen, validated).
- :func:`walking_reference` → :class:`WalkingReference` — the tracked reference built from a
  :class:`controller.gait.planner.GaitPlan` (optionally with a preview-control hip path).
- :class:`Stabilizer` — per-sample law: CoM estimate, ZMP target, ankle admittance,
  swing-foot levelling, footprint re-anchoring → joint references.
- :class:`ComEstimator` — CoM from ``q`` and the pelvis attitude.
- :func:`preview_com` — cart-table ZMP preview control.
"""

from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.estimator import ComEstimator
from controller.stabilizer.preview import preview_com
from controller.stabilizer.reference import WalkingReference, walking_reference
from controller.stabilizer.stabilizer import Stabilizer

__all__ = [
    "ComEstimator",
    "Stabilizer",
    "StabilizerConfig",
    "WalkingReference",
    "preview_com",
    "walking_reference",
]

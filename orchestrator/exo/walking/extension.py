"""The ``stabilizer`` scenario extension: walking reference and stabiliser block.

Registered in :data:`orchestrator.exo.scenario.extensions.EXTENSION_MODULES`. The controller
keeps the one default exoskeleton tuning the standard system built it with
(``controller/tuning.toml`` ``[exoskeleton]`` plus the scenario's ``[controller]``
overrides, the same for planner and CSV references). With a planned gait (``[gait]``) on
the floating base with ``[stabilizer] enabled = true`` (the default) its ``build`` hook

1. builds the :class:`~controller.stabilizer.reference.WalkingReference` from the plan and
   puts it into the ``reference`` block (so ``reference.q_ref`` is what is tracked, and the
   plant starts in its first posture),
2. inserts :class:`~.component.StabilizerBlock` ``stabilizer`` between ``reference`` and
   ``controller`` (Gauss–Seidel: it reads the plant outputs at ``t_k``),
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.stabilizer import Stabilizer
from orchestrator.exo.animate import write_gif
from orchestrator.exo.plots import walking_figures
from orchestrator.exo.scenario.blocks import ReferenceSource
from orchestrator.exo.scenario.extensions import (
    BuildContext,
    Extension,
    PostContext,
    register_extension,
)
from orchestrator.exo.scenario.memo import walking_reference
from orchestrator.exo.scenario.reference import on_grid
from orchestrator.exo.walking.component import MEASURED, StabilizerBlock

__all__ = ["EXTENSION", "build", "parse"]


def parse(table: Mapping[str, Any], where: str) -> StabilizerConfig:
    """The ``[stabilizer]`` table as a :class:`StabilizerConfig` (defaults when empty)."""
    return StabilizerConfig.from_mapping(table)


def build(ctx: BuildContext) -> None:
    """Wire the stabiliser into the standard system (see the module docstring)."""
    sc = ctx.scenario
    cfg = sc.extras.get("stabilizer") if sc.extras else None
    if ctx.plan is None or ctx.params is None or cfg is None:
        return
    if not cfg.enabled or sc.plant.base != "floating":
        return
    cfg = cfg.for_actuators(sc.plant.actuators)  # the plant preset's attitude filter
    sys_ = ctx.system
    h = float(ctx.reference[0][1] - ctx.reference[0][0])
    ref = walking_reference(ctx.plan, ctx.params, cfg)
    t_grid = ctx.reference[0]
    _, q, dq, ddq = on_grid((ref.t, ref.q, ref.dq, ref.ddq), t_grid)
    old = sys_.component("reference")
    new_ref = ReferenceSource("reference", t0=float(t_grid[0]), h=h, q=q, dq=dq, ddq=ddq)
    sys_.components[sys_.names().index("reference")] = new_ref
    old.free()
    starts = sys_.start_values.setdefault("plant", {})
    given = sc.plant.parameters
    for i in range(1, 11):
        if f"q0[{i}]" in starts and f"q0[{i}]" not in given:  # the file's q0 wins
            starts[f"q0[{i}]"] = float(q[0, i - 1])
    stab = StabilizerBlock("stabilizer", Stabilizer(ref, ctx.params, cfg, h))
    sys_.add(stab, after="reference")
    for name in MEASURED:
        sys_.connect(f"plant.{name}", f"stabilizer.{name}")
    for i in range(1, 11):
        sys_.reroute(f"controller.y_ref[{i}]", f"stabilizer.q_ref[{i}]")
        sys_.reroute(f"controller.dy_ref[{i}]", f"stabilizer.dq_ref[{i}]")
        sys_.reroute(f"controller.ddy_ref[{i}]", f"stabilizer.ddq_ref[{i}]")
    if sys_.record is not None:
        sys_.record += ["stabilizer.*"]


def summarize(ctx: PostContext) -> Mapping[str, Any]:
    """Walking extras: CoM-estimate error against the plant's true CoM (validation only)
    [m], and the joint tracking error against what the controller was asked to track
    (the stabiliser's output, which adds the balance offsets to ``reference.q_ref``) [rad].
    """
    rec = ctx.records
    names = rec.dtype.names or ()
    if "stabilizer.com_est[1]" not in names or "plant.com[1]" not in names or len(rec) == 0:
        return {}
    est = np.column_stack([rec[f"stabilizer.com_est[{i}]"] for i in (1, 2, 3)])
    true = np.column_stack([rec[f"plant.com[{i}]"] for i in (1, 2, 3)])
    err = np.linalg.norm(est - true, axis=1)
    out: dict[str, Any] = {"com_estimate_rms_error_m": float(np.sqrt(np.mean(err ** 2))),
                           "com_estimate_max_error_m": float(err.max())}
    if all(f"stabilizer.q_ref[{i}]" in names and f"plant.q[{i}]" in names
           for i in range(1, 11)):
        e = np.column_stack([rec[f"stabilizer.q_ref[{i}]"] - rec[f"plant.q[{i}]"]
                             for i in range(1, 11)])
        out["tracking_rms_error_rad"] = [float(v) for v in np.sqrt(np.mean(e ** 2, axis=0))]
        out["tracking_max_error_rad"] = [float(v) for v in np.max(np.abs(e), axis=0)]
    return out


def postprocess(ctx: PostContext) -> None:
    """Write the walking figures (Fig. 9 b measured, 10, 11, CoM/ZMP) into ``out_dir``."""
    if ctx.out_dir is None or ctx.plan is None:
        return
    walking_figures(ctx.records, ctx.params, ctx.plan, ctx.out_dir)
    if getattr(ctx.scenario.output, "animate", False):
        write_gif(ctx.records, ctx.params, ctx.plan, Path(ctx.out_dir) / "walk.gif")


EXTENSION = register_extension(Extension(name="stabilizer", parse=parse, build=build,
                                         summarize=summarize, postprocess=postprocess))

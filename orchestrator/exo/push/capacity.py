"""Push capacity per cell (law × preset × load × step adjustment × direction), by bisection
rounds on Dask.

Each cell is one :class:`~.bisection.Bisection` over the push force of a 0.1 s pelvis push
(``[disturbance]`` ``push_force``, ``push_direction``, ``push_time``, ``push_duration``) in
an otherwise fixed scenario. A round takes the next force of every unfinished cell and runs
those walks together with :func:`orchestrator.exo.sweep.run_sweep` (so rounds use every
worker, and ``DIR/walks/runs/<id>/`` keeps each walk's scenario and summary: a rerun with
``resume`` skips the walks already done); the bisections advance on the outcomes. A walk
survives a push when its ``walk_success`` is true. The impulse is force × duration [N·s].
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from orchestrator.cosim.files import write_json
from orchestrator.exo.push.bisection import Bisection
from orchestrator.exo.sweep.execute import run_sweep
from orchestrator.exo.sweep.plan import RunTask, run_id_of

__all__ = ["DIRECTIONS", "Cell", "CellResult", "PushSetup", "cells_of", "push_capacity",
           "read_results", "write_results"]

DIRECTIONS: dict[str, tuple[float, float, float]] = {
    "forward": (1.0, 0.0, 0.0), "back": (-1.0, 0.0, 0.0),
    "left": (0.0, 1.0, 0.0), "right": (0.0, -1.0, 0.0)}
"""Push directions on the pelvis, world axes (x forward, y left)."""


@dataclass(frozen=True, kw_only=True)
class PushSetup:
    """The search's fixed settings.

    Parameters
    ----------
    max_impulse : float
        Largest impulse tried [N·s].
    tolerance : float
        Width of the final bracket [N·s].
    push_time : float
        Push start [s] (4.82 s: the middle of the nominal plan's fifth single support).
    duration : float
        Push duration [s].
    """

    max_impulse: float = 80.0  # [N·s]
    tolerance: float = 5.0  # [N·s]
    push_time: float = 4.82  # [s]
    duration: float = 0.1  # [s]

    def __post_init__(self) -> None:
        for name in ("max_impulse", "tolerance", "duration"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if self.push_time < 0.0:
            raise ValueError(f"push_time must be >= 0 s, got {self.push_time}")


@dataclass(frozen=True, kw_only=True)
class Cell:
    """One bisection: ``law`` (controller type), ``actuators`` preset, ``load`` (payload
    mass [kg]), ``step_adjust`` and ``direction`` (a key of :data:`DIRECTIONS`)."""

    law: str
    actuators: str
    load: float
    step_adjust: bool
    direction: str

    def values(self, force: float, setup: PushSetup) -> tuple[tuple[str, Any], ...]:
        """The walk's scenario values (dotted paths) for a push of ``force`` [N]."""
        return (("controller.type", self.law), ("plant.actuators", self.actuators),
                ("plant.parameters.payload_mass", float(self.load)),
                ("stabilizer.step_adjust", bool(self.step_adjust)),
                ("disturbance.push_direction", list(DIRECTIONS[self.direction])),
                ("disturbance.push_force", round(float(force), 6)),
                ("disturbance.push_time", float(setup.push_time)),
                ("disturbance.push_duration", float(setup.duration)))


@dataclass(kw_only=True)
class CellResult:
    """A cell's search and its outcome (``capacity_Ns``: the largest impulse survived
    [N·s]; ``at_least``: the largest one tried survived)."""

    cell: Cell
    search: Bisection
    walks: list[dict[str, Any]] = field(default_factory=list)

    def capacity_Ns(self, setup: PushSetup) -> float:
        """The largest impulse survived [N·s]."""
        return self.search.lo * setup.duration

    def as_dict(self, setup: PushSetup) -> dict[str, Any]:
        """Plain data for the JSON file."""
        return {"law": self.cell.law, "actuators": self.cell.actuators,
                "load_kg": self.cell.load, "step_adjust": self.cell.step_adjust,
                "direction": self.cell.direction,
                "capacity_Ns": self.capacity_Ns(setup),
                "fail_Ns": None if self.search.hi is None else self.search.hi * setup.duration,
                "at_least": self.search.at_least, "walks": self.walks}


def cells_of(laws: Sequence[str], actuators: Sequence[str], loads: Sequence[float],
             adjust: Sequence[bool], directions: Sequence[str]) -> list[Cell]:
    """Every combination, in this nesting order (``directions`` fastest); ``ValueError``
    for an unknown direction."""
    for d in directions:
        if d not in DIRECTIONS:
            raise ValueError(f"unknown push direction {d!r} (one of {', '.join(DIRECTIONS)})")
    return [Cell(law=lw, actuators=a, load=float(m), step_adjust=bool(s), direction=d)
            for lw in laws for a in actuators for m in loads for s in adjust
            for d in directions]


def _task(cell: Cell, force: float, setup: PushSetup, base: Mapping[str, Any],
          base_dir: str, index: int) -> RunTask:
    values = cell.values(force, setup)
    doc = copy.deepcopy(dict(base))
    doc.setdefault("output", {})["figures"] = False
    for path, value in values:
        node = doc
        *parents, leaf = path.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return RunTask(run_id=run_id_of(values), index=index, grid_index=index, draw=0,
                   seed=None, values=values, document=doc, base_dir=base_dir)


def push_capacity(client: Any, cells: Sequence[Cell], setup: PushSetup, out_dir: Path, *,
                  base: Mapping[str, Any] | None = None, base_dir: str = ".",
                  resume: bool = False,
                  on_walk: Callable[[Cell, float, dict[str, Any]], None] | None = None,
                  on_round: Callable[[int, int], None] | None = None) -> list[CellResult]:
    """Run every cell's bisection (module docstring).

    Parameters
    ----------
    client : distributed.Client
    cells : sequence of Cell
    setup : PushSetup
    out_dir : pathlib.Path
        ``DIR``; the walks go to ``DIR/walks``.
    base : mapping, optional
        Base scenario document (``{}``: the default walk).
    base_dir : str
        Directory that the base document's relative paths are resolved against.
    resume : bool
        Reuse walks already in ``DIR/walks`` (same values and document).
    on_walk : callable, optional
        ``on_walk(cell, force [N], row)`` after each walk (progress).
    on_round : callable, optional
        ``on_round(round, walks)`` before each round.

    Returns
    -------
    list of CellResult
        In ``cells`` order.
    """
    f_max = setup.max_impulse / setup.duration
    tol = setup.tolerance / setup.duration
    results = [CellResult(cell=c, search=Bisection(f_max=f_max, tol=tol)) for c in cells]
    walks_dir = Path(out_dir) / "walks"
    varied = [p for p, _ in cells[0].values(0.0, setup)] if cells else []
    n = 0
    while True:
        todo = [(r, r.search.next_force()) for r in results if not r.search.done]
        if not todo:
            return results
        n += 1
        if on_round is not None:
            on_round(n, len(todo))
        tasks = [_task(r.cell, f, setup, base or {}, base_dir, i)
                 for i, (r, f) in enumerate(todo)]
        report = None if on_walk is None else _reporter(
            {t.run_id: rf for t, rf in zip(tasks, todo)}, on_walk, setup)
        outcome = run_sweep(client, tasks, walks_dir, varied, resume=resume, on_row=report)
        for (r, f), row in zip(todo, outcome.rows):
            walk = _walk(row, f, setup)
            r.search.record(f, bool(walk["walk_success"]))
            r.walks.append(walk)


def _reporter(by_id: dict[str, tuple[CellResult, float]],
              on_walk: Callable[[Cell, float, dict[str, Any]], None], setup: PushSetup
              ) -> Callable[[dict[str, Any], bool], None]:
    """``run_sweep``'s ``on_row``: ``on_walk(cell, force, walk)`` as each walk ends."""
    def done(row: dict[str, Any], _skipped: bool) -> None:
        r, f = by_id[row["run_id"]]
        on_walk(r.cell, f, _walk(row, f, setup))
    return done


def _walk(row: dict[str, Any], force: float, setup: PushSetup) -> dict[str, Any]:
    """A walk's entry in a cell's result from its sweep row."""
    s = row.get("summary") or {}
    return {"run_id": row["run_id"], "force_N": force, "impulse_Ns": force * setup.duration,
            "status": row["status"], "walk_success": s.get("walk_success"),
            "clean_walk": s.get("clean_walk"), "fall_time_s": s.get("fall_time_s")}


def _fmt(r: CellResult, setup: PushSetup) -> str:
    v = r.capacity_Ns(setup)
    return f"≥ {v:.0f}" if r.search.at_least else f"{v:.1f}"


def write_results(results: Sequence[CellResult], setup: PushSetup, out_dir: Path) -> list[Path]:
    """Write ``DIR/push_capacity.json`` (setup, every cell with its walks) and
    ``DIR/push_capacity.md`` (one row per law, preset, load and step adjustment, one
    column per direction: the capacity [N·s], "≥" where the largest impulse tried
    survived); returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    js = out_dir / "push_capacity.json"
    write_json(js, {"setup": {"max_impulse_Ns": setup.max_impulse,
                              "tolerance_Ns": setup.tolerance, "push_time_s": setup.push_time,
                              "push_duration_s": setup.duration,
                              "survived": "walk_success"},
                    "cells": [r.as_dict(setup) for r in results]})
    dirs = list(dict.fromkeys(r.cell.direction for r in results))
    rows: dict[tuple[str, str, float, bool], dict[str, str]] = {}
    for r in results:
        c = r.cell
        rows.setdefault((c.law, c.actuators, c.load, c.step_adjust), {})[c.direction] = \
            _fmt(r, setup)
    lines = [(f"Push capacity [N·s]: largest impulse of a {setup.duration:g} s pelvis push at "
              f"t = {setup.push_time:g} s that the walk survives (walk_success), bisection to "
              f"{setup.tolerance:g} N·s up to {setup.max_impulse:g} N·s."), "",
             "| law | actuators | load [kg] | step adjustment | " + " | ".join(dirs) + " |",
             "|---|---|---|---|" + "---|" * len(dirs)]
    for (law, act, load, adj), cols in rows.items():
        lines.append(f"| {law} | {act} | {load:g} | {'on' if adj else 'off'} | "
                     + " | ".join(cols.get(d, "") for d in dirs) + " |")
    md = out_dir / "push_capacity.md"
    md.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [js, md]


def read_results(path: Path) -> tuple[list[CellResult], PushSetup]:
    """The cells and setup of a ``push_capacity.json`` that :func:`write_results` wrote
    (each cell's search rebuilt from its walks)."""
    doc = json.loads(Path(path).read_text(encoding="utf-8"))
    st = doc["setup"]
    setup = PushSetup(max_impulse=st["max_impulse_Ns"], tolerance=st["tolerance_Ns"],
                      push_time=st["push_time_s"], duration=st["push_duration_s"])
    out = []
    for c in doc["cells"]:
        r = CellResult(cell=Cell(law=c["law"], actuators=c["actuators"], load=c["load_kg"],
                                 step_adjust=c["step_adjust"], direction=c["direction"]),
                       search=Bisection(f_max=setup.max_impulse / setup.duration,
                                        tol=setup.tolerance / setup.duration),
                       walks=list(c["walks"]))
        for w in r.walks:
            r.search.record(w["force_N"], bool(w["walk_success"]))
        out.append(r)
    return out, setup

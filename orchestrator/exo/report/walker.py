"""One run's walk as report data: its frames (the plant's shapes posed per frame), the
scene's markers and the linked plots' series, all from the run's results directory.

The frames are the recorded samples thinned to at most :data:`MAX_FPS` of simulated time;
each body's world pose comes from :func:`plant_fmu.replay.replay` (DART, fed the recorded
pelvis pose and joint angles). The plots take every ``k``-th sample so that a series has
at most :data:`MAX_PLOT_POINTS` points.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from orchestrator.cosim.recording import read_results
from orchestrator.exo.report.errors import ReportError
from orchestrator.exo.scenario.metrics import exact_view
from orchestrator.exo.scenario.record import SCENARIO_FILE
from orchestrator.exo.scenario.walk_metrics import SIDES, body_weight, touchdowns
from plant_fmu.fmu_variables import exo_params, parameter_values
from plant_fmu.params import N_JOINTS
from plant_fmu.replay import replay

__all__ = ["MAX_FPS", "MAX_PLOT_POINTS", "Walker", "frame_indices", "load_walker"]

MAX_FPS = 60.0
"""Most frames per second of simulated time [1/s]."""
MAX_PLOT_POINTS = 2500
"""Most points of one plotted series [-]."""


@dataclass(frozen=True)
class Walker:
    """A run ready to draw.

    Attributes
    ----------
    name : str
        Label (the controller, or the directory's name).
    directory : pathlib.Path
    data : dict
        JSON-ready payload of the page script (see :func:`load_walker`).
    summary, record : dict
        ``summary.json`` and ``scenario.json`` (empty when the run wrote none).
    """

    name: str
    directory: Path
    data: dict[str, Any]
    summary: dict[str, Any]
    record: dict[str, Any]


def _cols(rec: np.ndarray, name: str, n: int, directory: Path) -> NDArray[np.float64]:
    names = [name] if n == 1 else [f"{name}[{i}]" for i in range(1, n + 1)]
    missing = [c for c in names if c not in (rec.dtype.names or ())]
    if missing:
        raise ReportError(str(directory), f"the results lack {missing[0]} (a report needs "
                                          "every plant output recorded)")
    return np.column_stack([np.asarray(rec[c], dtype=float) for c in names])


def _optional(rec: np.ndarray, name: str, n: int) -> NDArray[np.float64] | None:
    names = [f"{name}[{i}]" for i in range(1, n + 1)]
    if not all(c in (rec.dtype.names or ()) for c in names):
        return None
    return np.column_stack([np.asarray(rec[c], dtype=float) for c in names])


def _round(a: NDArray[np.float64] | None, decimals: int) -> Any:
    return None if a is None else np.round(a, decimals).tolist()


def _read_json(path: Path) -> dict[str, Any]:
    if not path.is_file():
        return {}
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ReportError(str(path), f"unreadable JSON ({exc})") from None


def frame_indices(t: NDArray[np.float64]) -> NDArray[np.intp]:
    """Indices of the frames: every ``k``-th sample, ``k`` the fewest that keeps at most
    :data:`MAX_FPS` frames per second of simulated time, and the last sample."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    k = max(1, math.ceil(1.0 / (MAX_FPS * dt) - 1e-9))
    idx = np.arange(0, len(t), k)
    return idx if idx[-1] == len(t) - 1 else np.append(idx, len(t) - 1)


def _frames(rec: np.ndarray, start: dict[str, Any], directory: Path) -> dict[str, Any]:
    t = np.asarray(rec["time"], dtype=float)
    idx = frame_indices(t)
    pos = _cols(rec, "plant.pelvis_pos", 3, directory)[idx]
    rp = replay(start, pos, _cols(rec, "plant.pelvis_rpy", 3, directory)[idx],
                _cols(rec, "plant.q", N_JOINTS, directory)[idx])
    poses = rp.poses[:, :, :3, :]  # rows 0-2 of each 4x4 pose, row-major: R | p
    flat = np.concatenate([np.round(poses[..., :3], 10).reshape(len(idx), -1, 9),
                           poses[..., 3]], axis=2).reshape(len(idx), -1)
    contact = {s: _cols(rec, f"plant.F_z_{s}", 1, directory)[idx, 0] > 1.0 for s in SIDES}
    cop = {}
    for s in SIDES:
        c = _cols(rec, f"plant.cop_{s}", 2, directory)[idx]
        cop[s] = [xy if on else None for xy, on in zip(np.round(c, 5).tolist(), contact[s])]
    push = _optional(rec, "push.F", 3)
    return {
        "t": t[idx].tolist(),
        "bodies": list(rp.bodies),
        "boxes": [{"body": rp.bodies.index(b.body), "size": b.size.tolist(),
                   "offset": b.offset[:3].ravel().tolist()} for b in rp.boxes],
        "terrain": [{"size": b.size.tolist(), "offset": b.offset[:3].ravel().tolist()}
                    for b in rp.terrain],
        "poses": flat.tolist(),  # per frame, per body: R (9, row-major) then p (3) [m]
        "com": _round(_cols(rec, "plant.com", 3, directory)[idx], 5),
        "zmp": _round(_cols(rec, "plant.zmp", 2, directory)[idx], 5),
        "cop": cop,
        "push": None if push is None or not np.any(push) else _round(push[idx], 3),
        "fallen": bool(np.any(_cols(rec, "plant.fallen", 1, directory)[idx, 0] > 0.5)),
    }


def _plots(rec: np.ndarray, start: dict[str, Any], record: dict[str, Any],
           directory: Path) -> dict[str, Any]:
    t = np.asarray(rec["time"], dtype=float)
    every = max(1, math.ceil(len(t) / MAX_PLOT_POINTS))
    s = slice(None, None, every)
    q = _cols(rec, "plant.q", N_JOINTS, directory)
    q_ref = _cols(rec, "reference.q_ref", N_JOINTS, directory)
    track = _optional(rec, "stabilizer.q_ref", N_JOINTS)
    deg = np.degrees
    F = {side: _cols(rec, f"plant.F_z_{side}", 1, directory)[:, 0] for side in SIDES}
    ankle = {side: _cols(rec, f"plant.ankle_{side}", 3, directory) for side in SIDES}
    weight = body_weight(F["right"] + F["left"])
    tds = {side: [[float(t[d.k]), float(F[side][d.k])]
                  for d in touchdowns(t, F[side], ankle[side][:, 2], weight, side)]
           for side in SIDES}
    plan = record.get("plan") or {}
    zmp = _cols(rec, "plant.zmp", 2, directory)
    return {
        "t": np.round(t[s], 6).tolist(),
        "q_deg": _round(deg(q[s]).T, 4),
        "q_ref_deg": _round(deg(q_ref[s]).T, 4),
        "q_track_deg": None if track is None else _round(deg(track[s]).T, 4),
        "e_deg": _round(deg((q_ref - q)[s]).T, 4),
        "tau": _round(_cols(rec, "controller.u", N_JOINTS, directory)[s].T, 3),
        "tau_max": list(exo_params(parameter_values(start)).tau_max),
        "F_z": {side: _round(F[side][s], 2) for side in SIDES},
        "touchdowns": tds,
        "zmp": _round(zmp[s].T, 5),
        "zmp_plan": ({"t": plan["t"], "x": plan["zmp_x"], "y": plan["zmp_y"]}
                     if plan else None),
    }


def load_walker(directory: str | Path, name: str | None = None) -> Walker:
    """Read a run's results directory into a :class:`Walker`.

    Parameters
    ----------
    directory : str or pathlib.Path
        Holds ``results.csv`` (or ``.parquet``), ``summary.json`` and, when written by this
        version, ``scenario.json`` (the plant's start values and the plan); without it the
        plant's default parameters and the summary's ``base`` and ``terrain`` are used.
    name : str, optional
        Label; by default the summary's controller (else the directory's name).

    Raises
    ------
    ReportError
        Unreadable files, or results without the plant outputs a replay needs.
    """
    d = Path(directory)
    summary = _read_json(d / "summary.json")
    record = _read_json(d / SCENARIO_FILE)
    start = dict(record.get("plant_start") or {})
    for key in ("base", "terrain"):
        if key not in start and isinstance(summary.get(key), str):
            start[key] = summary[key]
    try:
        rec = exact_view(read_results(d))  # the body as it moved, not as sensed
    except (OSError, ValueError) as exc:
        raise ReportError(str(d), f"unreadable results ({exc})") from None
    if len(rec) < 2:
        raise ReportError(str(d), "the results hold fewer than two samples")
    plan = record.get("plan") or {}
    p = exo_params(parameter_values(start))
    label = name or str(summary.get("controller") or d.resolve().name)
    data = {"name": label, "frames": _frames(rec, start, d),
            "sole": {"front": p.l_ff, "back": p.l_fb, "width": p.foot_width, "height": p.l_fh},
            "plots": _plots(rec, start, record, d),
            "footsteps": plan.get("footsteps") or [],
            "fall_time": summary.get("fall_time_s")}
    return Walker(name=data["name"], directory=d, data=data, summary=summary, record=record)

"""The summary of a scenario run: tracking, torque, walking and balance metrics.

Every metric is computed from the recorded results (what the plant FMU reported); the plan
is only what they are compared with. The walking keys (measured touchdowns, distance,
landing and ZMP errors, ``walk_success``) are :mod:`orchestrator.exo.scenario.walk_metrics`'s,
the stumble rules (unplanned lifts, joint stops, ``clean_walk``)
:mod:`orchestrator.exo.scenario.stumbles`'.
Keys that do not apply (no gait, foreign plant) are ``None``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from orchestrator.exo.scenario.stumbles import clean_walk, joint_limit_time
from orchestrator.exo.scenario.walk_metrics import walk_metrics

__all__ = [
    "STATUS_OF",
    "cop_metrics",
    "exact_view",
    "joint_limit_metrics",
    "stairs_climbed",
    "summarize",
    "tracking_metrics",
]

STATUS_OF = {"completed": "completed", "stopped": "fallen", "discarded": "error",
             "error": "error", "interrupted": "interrupted"}
"""summary ``status`` for each master status (a stop signal is the plant's ``fallen``)."""


def _cols(rec: np.ndarray, names: list[str]) -> NDArray[np.float64] | None:
    fields = rec.dtype.names or ()
    if not all(n in fields for n in names) or len(rec) == 0:
        return None
    return np.column_stack([np.asarray(rec[n], dtype=float) for n in names])


def _list(x: NDArray[np.float64] | None) -> list[float] | None:
    return None if x is None else [float(v) for v in x]


def exact_view(rec: np.ndarray) -> np.ndarray:
    """``rec`` with every ``plant.<name>`` column replaced by its exact twin
    ``plant.<name>_true`` where one was recorded (``q[3]`` by ``q_true[3]``, ``F_z_left`` by
    ``F_z_left_true``): metrics and figures judge what the body did, not what the sensors
    reported. A copy when anything is replaced, else ``rec`` itself."""
    names = rec.dtype.names or ()
    have = set(names)
    pairs = []
    for n in names:
        if not n.startswith("plant.") or "_true" in n:
            continue
        base, bracket, index = n.partition("[")
        twin = f"{base}_true{bracket}{index}"
        if twin in have:
            pairs.append((n, twin))
    if not pairs:
        return rec
    out = rec.copy()
    for n, twin in pairs:
        out[n] = rec[twin]
    return out


def energy_metrics(rec: np.ndarray, n: int) -> dict[str, Any]:
    """Actuator work ``∫|τ·q̇| dt`` per joint and in all [J] (trapezoidal rule), with the
    torque the actuator delivered (``plant.tau_applied``, else the command ``controller.u``)
    and the joint velocity (``plant.dq``; exact where :func:`exact_view` applied)."""
    out: dict[str, Any] = {"energy_J": None, "energy_total_J": None}
    tau = _cols(rec, [f"plant.tau_applied[{i}]" for i in range(1, n + 1)])
    if tau is None:
        tau = _cols(rec, [f"controller.u[{i}]" for i in range(1, n + 1)])
    dq = _cols(rec, [f"plant.dq[{i}]" for i in range(1, n + 1)])
    if tau is None or dq is None or len(rec) < 2:
        return out
    p = np.abs(tau * dq)
    dt = np.diff(np.asarray(rec["time"], dtype=float))[:, None]
    e = np.sum(0.5 * (p[1:] + p[:-1]) * dt, axis=0)
    out["energy_J"] = _list(e)
    out["energy_total_J"] = float(e.sum())
    return out


def tracking_metrics(rec: np.ndarray, n: int, position: str) -> dict[str, Any]:
    """RMS / max ``|q_ref − q|`` per joint [rad] and RMS / peak ``|u|`` per joint [N·m]."""
    q = _cols(rec, [f"plant.{position.format(i=i)}" for i in range(1, n + 1)])
    q_ref = _cols(rec, [f"reference.q_ref[{i}]" for i in range(1, n + 1)])
    u = _cols(rec, [f"controller.u[{i}]" for i in range(1, n + 1)])
    out: dict[str, Any] = {"rms_error_rad": None, "max_error_rad": None,
                           "rms_torque_Nm": None, "peak_torque_Nm": None}
    if q is not None and q_ref is not None:
        e = q_ref - q
        out["rms_error_rad"] = _list(np.sqrt(np.mean(e ** 2, axis=0)))
        out["max_error_rad"] = _list(np.max(np.abs(e), axis=0))
    if u is not None:
        out["rms_torque_Nm"] = _list(np.sqrt(np.mean(u ** 2, axis=0)))
        out["peak_torque_Nm"] = _list(np.max(np.abs(u), axis=0))
    return out


def cop_metrics(rec: np.ndarray, params: Any) -> dict[str, Any]:
    """Measured ZMP (``plant.zmp``) inside the measured support polygon.

    The polygon is the convex hull of the soles of the feet in contact (``contact_*``), each
    a rectangle of ``l_ff``, ``l_fb``, ``foot_width`` around the measured ankle with the
    measured foot yaw. Samples without any contact are not counted.

    Returns
    -------
    dict
        ``cop_in_support_fraction`` [-] and ``min_cop_margin_m`` [m] (signed, > 0 inside),
        ``None`` when the plant does not report these signals.
    """
    from controller.gait.zmp import foot_rectangles, signed_margin_hull
    none = {"cop_in_support_fraction": None, "min_cop_margin_m": None}
    zmp = _cols(rec, ["plant.zmp[1]", "plant.zmp[2]"])
    rects, contact = [], []
    for side in ("right", "left"):
        ank = _cols(rec, [f"plant.ankle_{side}[1]", f"plant.ankle_{side}[2]"])
        yaw = _cols(rec, [f"plant.foot_rpy_{side}[3]"])
        c = _cols(rec, [f"plant.contact_{side}"])
        if ank is None or yaw is None or c is None:
            return none
        rects.append(foot_rectangles(ank, params.l_ff, params.l_fb, params.foot_width,
                                     yaw[:, 0]) if params is not None else None)
        contact.append(c[:, 0] > 0.5)
    if zmp is None or params is None:
        return none
    right, left = contact
    any_contact = right | left
    if not any_contact.any():
        return none
    # per sample the soles in contact: both, or the one twice (its own hull)
    first = np.where(right[:, None, None], rects[0], rects[1])
    second = np.where(left[:, None, None], rects[1], rects[0])
    corners = np.concatenate([first, second], axis=1)[any_contact]
    m = signed_margin_hull(zmp[any_contact], corners)
    return {"cop_in_support_fraction": float(np.mean(m >= 0.0)),
            "min_cop_margin_m": float(m.min())}


def stairs_climbed(rec: np.ndarray, scenario: Any, params: Any) -> int | None:
    """Highest stair level a foot stood on in contact: round((z_ankle − l_fh) / rise)."""
    if scenario.plant.terrain != "stairs" or params is None or scenario.gait is None:
        return None
    best = 0
    rise = scenario.gait.stair_rise
    for side in ("right", "left"):
        z = _cols(rec, [f"plant.ankle_{side}[3]"])
        c = _cols(rec, [f"plant.contact_{side}"])
        if z is None or c is None:
            return None
        on = c[:, 0] > 0.5
        if on.any():
            level = np.rint((z[on, 0] - params.l_fh) / rise)
            best = max(best, int(min(level.max(), scenario.gait.stair_count)))
    return best


def joint_limit_metrics(rec: np.ndarray, n: int, position: str, params: Any
                        ) -> dict[str, Any]:
    """The joints against their limits ``q_min``/``q_max`` (``params``, the exoskeleton's).

    Returns
    -------
    dict
        ``joint_limit_time_s``: time with a joint on its stop [s]
        (:func:`~orchestrator.exo.scenario.stumbles.joint_limit_time`, exact ``q`` where
        :func:`exact_view` applied); ``reference_margin_rad``: per joint the smallest
        distance of the walking reference ``reference.q_ref[i]`` to its nearer limit [rad]
        (< 0: the reference asks for more than the joint can do). ``None`` without the
        exoskeleton's parameters or the columns.
    """
    out: dict[str, Any] = {"joint_limit_time_s": None, "reference_margin_rad": None}
    if params is None or len(params.q_min) != n:
        return out
    lo, hi = np.asarray(params.q_min, dtype=float), np.asarray(params.q_max, dtype=float)
    q = _cols(rec, [f"plant.{position.format(i=i)}" for i in range(1, n + 1)])
    if q is not None:
        t = np.asarray(rec["time"], dtype=float)
        out["joint_limit_time_s"] = joint_limit_time(t, q, lo, hi)
    q_ref = _cols(rec, [f"reference.q_ref[{i}]" for i in range(1, n + 1)])
    if q_ref is not None:
        out["reference_margin_rad"] = _list(np.minimum(q_ref - lo, hi - q_ref).min(axis=0))
    return out


def summarize(*, scenario: Any, result: Any, plan: Any, params: Any, wall_time: float,
              records: np.ndarray | None = None) -> dict[str, Any]:
    """All ``summary.json`` keys of a run (see the table in docs/cosim.md), from
    ``records`` = :func:`exact_view` of the run's records (computed here when not given)."""
    rec = exact_view(result.records) if records is None else records
    status = STATUS_OF.get(result.status, "error")
    fallen = status == "fallen"
    exo = scenario.is_exoskeleton
    end = float(result.end_time)
    sim_time = end - float(rec["time"][0]) if len(rec) else 0.0
    walk = walk_metrics(rec, plan if exo else None, fallen=fallen,
                        completed=status == "completed")
    out: dict[str, Any] = {
        "status": status,
        "reason": result.reason,
        "controller": scenario.controller.type,
        "terrain": scenario.plant.terrain if exo else None,
        "base": scenario.plant.base if exo else None,
        "algorithm": scenario.master.algorithm,
        "comm_step_s": scenario.master.step,
        "n_comm_steps": int(result.n_steps),
        "sim_time_s": sim_time,
        "wall_time_s": wall_time,
        "real_time_factor": (sim_time / wall_time) if wall_time > 0 else None,
        "steps_completed": walk["steps_completed"],
        "stairs_climbed": stairs_climbed(rec, scenario, params),
        "fallen": fallen if (exo or fallen) else None,
        "fall_time_s": end if fallen else None,
    }
    out.update({k: v for k, v in walk.items() if k != "steps_completed"})
    out.update(joint_limit_metrics(rec, scenario.plant.n_joints, scenario.plant.position,
                                   params if exo else None))
    out["clean_walk"] = clean_walk(walk, out["joint_limit_time_s"])
    out.update(tracking_metrics(rec, scenario.plant.n_joints, scenario.plant.position))
    out.update(energy_metrics(rec, scenario.plant.n_joints))
    out["actuators"] = scenario.plant.actuators if exo else None
    floating = exo and scenario.plant.base == "floating"
    out.update(cop_metrics(rec, params) if floating else
               {"cop_in_support_fraction": None, "min_cop_margin_m": None})
    return out

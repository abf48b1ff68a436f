"""What ``exocosim tune`` writes from the stored studies: ``tuned.toml``, ``tune.csv`` and one
convergence plot per law (``convergence_<law>.png``).

Everything is rebuilt from the storage after every batch, so the files always describe every
trial stored so far, and an interrupted tuning still leaves a usable ``tuned.toml``.
``tuned.toml`` holds no time stamps or wall times: the same seed gives the same file.
"""

from __future__ import annotations

import copy
import csv
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from orchestrator.cosim.files import write_toml
from orchestrator.exo.figure_files import pyplot, save_figure

__all__ = ["convergence", "write_convergence_plot", "write_trials_csv", "write_tuned_toml"]


def _complete(study: Any) -> list[Any]:
    from optuna.trial import TrialState
    return study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))


def convergence(study: Any) -> tuple[list[int], list[float], list[float]]:
    """Trial numbers, costs and best-so-far costs [rad] of the complete trials."""
    numbers, costs, best = [], [], []
    for t in sorted(_complete(study), key=lambda t: t.number):
        numbers.append(t.number)
        costs.append(float(t.value))
        best.append(min(costs))
    return numbers, costs, best


def write_convergence_plot(study: Any, kind: str, path: Path) -> None:
    """Cost of every trial (dots) and the best so far (line), log scale."""
    plt = pyplot()
    _, costs, best = convergence(study)
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(range(1, len(costs) + 1), costs, "o", ms=4, label="trial")
    ax.step(range(1, len(best) + 1), best, where="post", label="best so far")
    if costs:
        ax.axhline(costs[0], color="grey", ls=":", label="default gains (trial 1)")
    ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("cost [rad]")
    ax.set_title(f"exocosim tune: {kind}")
    ax.legend(fontsize=8)
    save_figure(fig, path, dpi=100)


def write_trials_csv(studies: Mapping[str, Any], path: Path) -> None:
    """``tune.csv``: one row per stored trial of every law (factors, cost, each case)."""
    rows: list[dict[str, Any]] = []
    for kind, study in studies.items():
        best = float("inf")
        for t in sorted(study.get_trials(deepcopy=False), key=lambda t: t.number):
            row: dict[str, Any] = {"law": kind, "trial": t.number, "state": t.state.name,
                                   "cost_rad": t.value}
            if t.value is not None:
                best = min(best, float(t.value))
                row["best_so_far_rad"] = best
            row.update({f"factor.{k}": v for k, v in sorted(t.params.items())})
            for case, c in (t.user_attrs.get("cases") or {}).items():
                for k in ("walk_success", "status", "cost", "mean_rms_error_rad",
                          "steps_completed"):
                    row[f"{case}.{k}"] = c.get(k)
            rows.append(row)
    columns: list[str] = []
    for r in rows:
        columns += [k for k in r if k not in columns]
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)


def write_tuned_toml(studies: Mapping[str, Any], center: Mapping[str, Mapping[str, Any]],
                     path: Path, *, budget: int, cases: Sequence[str],
                     actuators: str = "ideal") -> None:
    """``tuned.toml``: the tuning file ``center`` plus ``[exoskeleton.<law>]`` = each law's
    best trial's gains and the actuator preset they were tuned on, ``actuators`` (laws
    without a complete trial keep ``center``'s table, if any)."""
    doc = {s: copy.deepcopy(dict(v)) for s, v in center.items()}
    lines = [("# exocosim tune: per-law gains of the best trial (the rest of the procedure "
              "is the file tuned from)."),
             f"# Budget {budget} walks per law; training cases: {', '.join(cases)}.",
             "# Use: exocosim run --tuning tuned.toml, or [controller] tuning = \"tuned.toml\"."]
    for kind, study in studies.items():
        done = _complete(study)
        if not done:
            continue
        best = min(done, key=lambda t: (float(t.value), t.number))
        first = min(done, key=lambda t: t.number)
        ok = sum(1 for c in (best.user_attrs.get("cases") or {}).values() if c["walk_success"])
        lines.append(f"# {kind}: best trial {best.number} of {len(done)}, cost "
                     f"{float(best.value):.6g} rad (default gains {float(first.value):.6g} "
                     f"rad), {ok}/{len(best.user_attrs.get('cases') or {})} training walks "
                     f"succeeded; seed {study.user_attrs.get('seed')}.")
        doc["exoskeleton"][kind] = {**dict(best.user_attrs["gains"]),
                                    "actuators": actuators}
    write_toml(path, doc, header="\n".join(lines) + "\n\n")

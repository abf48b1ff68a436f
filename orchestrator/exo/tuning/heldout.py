"""``exocosim compare --heldout``: the three laws on scenarios none was tuned on, several noise
seeds each, with statistics and a paired Wilcoxon signed-rank test.

Walks: every law × held-out case (:data:`~.scenarios.HELDOUT`) × noise seed, run through the
sweep machinery on Dask into ``DIR/heldout/`` (``sweep.csv``, ``runs/<id>/summary.json``;
``--resume`` keeps finished walks). Statistics over all walks of a law: mean ± std of the
RMS error of each joint [deg], of the peak torque (max over joints) [N·m] and the success
rate (``walk_success``). Test: for each (case, seed) pair the mean RMS error over joints
1…10 of TDE-iPIDESMC and of TDE-iPID; ``scipy.stats.wilcoxon(esmc, ipid,
alternative="less")`` — significant when p < :data:`ALPHA_TEST`. Figure
``DIR/heldout.png`` (:func:`write_heldout_plot`).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from orchestrator.exo.figure_files import pyplot, save_figure
from orchestrator.exo.sweep.plan import RunTask, run_id_of
from orchestrator.exo.tuning.scenarios import HELDOUT, case_documents

__all__ = ["ALPHA_TEST", "heldout_stats", "heldout_table", "heldout_tasks", "wilcoxon_esmc",
           "write_heldout_plot"]

ALPHA_TEST = 0.05
"""Significance level of the Wilcoxon test [-]."""


def heldout_tasks(base: Mapping[str, Any], base_dir: str, laws: Sequence[str],
                  seeds: Sequence[int], tuning: str | None) -> list[RunTask]:
    """One task per law × held-out case × seed (``[controller] tuning`` = ``tuning``; ``None``
    = the packaged defaults, labelled ``default``)."""
    tasks = []
    for kind in laws:
        for seed in seeds:
            for case, doc in case_documents(base, HELDOUT, seed).items():
                d = copy.deepcopy(doc)
                ctrl = {k: v for k, v in d.get("controller", {}).items() if k != "tuning"}
                d["controller"] = {**ctrl, "type": kind}
                if tuning is not None:
                    d["controller"]["tuning"] = tuning
                values = [("controller.type", kind), ("case", case),
                          ("disturbance.seed", seed), ("controller.tuning", tuning or "default")]
                tasks.append(RunTask(run_id=run_id_of(values), index=len(tasks), grid_index=0,
                                     draw=0, seed=None, values=tuple(values), document=d,
                                     base_dir=base_dir))
    return tasks


def _mean_error(summary: Mapping[str, Any] | None) -> float:
    errs = (summary or {}).get("rms_error_rad") or []
    return float(np.mean(errs)) if errs and all(e is not None for e in errs) else math.nan


def heldout_stats(rows: Sequence[Mapping[str, Any]]) -> dict[str, dict[str, Any]]:
    """Per law: walks, success rate, mean/std of RMS error per joint [rad] and peak torque."""
    out: dict[str, dict[str, Any]] = {}
    for kind in dict.fromkeys(r["values"]["controller.type"] for r in rows):
        mine = [r for r in rows if r["values"]["controller.type"] == kind]
        sums = [r.get("summary") or {} for r in mine]
        errs = np.array([s["rms_error_rad"] for s in sums if s.get("rms_error_rad")], float)
        peaks = np.array([max(s["peak_torque_Nm"]) for s in sums if s.get("peak_torque_Nm")])
        ok = [bool(s.get("walk_success")) for s in sums]
        out[kind] = {
            "walks": len(mine), "success_rate": float(np.mean(ok)) if ok else math.nan,
            "rms_error_mean_rad": errs.mean(axis=0).tolist() if errs.size else None,
            "rms_error_std_rad": errs.std(axis=0, ddof=1).tolist() if len(errs) > 1 else None,
            "peak_torque_mean_Nm": float(peaks.mean()) if peaks.size else None,
            "peak_torque_std_Nm": float(peaks.std(ddof=1)) if peaks.size > 1 else None,
            "per_case_success": {c: float(np.mean([bool((r.get("summary") or {})
                                                        .get("walk_success"))
                                                   for r in mine if r["values"]["case"] == c]))
                                 for c in dict.fromkeys(r["values"]["case"] for r in mine)},
        }
    return out


def wilcoxon_esmc(rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Paired test: is TDE-iPIDESMC's mean RMS error lower than TDE-iPID's?

    Pairs are the walks of the same (case, seed); a pair with a missing error is dropped.
    """
    from scipy.stats import wilcoxon

    def by_pair(kind: str) -> dict[tuple[str, int], float]:
        return {(r["values"]["case"], r["values"]["disturbance.seed"]):
                _mean_error(r.get("summary")) for r in rows
                if r["values"]["controller.type"] == kind}

    esmc, ipid = by_pair("tde-ipidesmc"), by_pair("tde-ipid")
    keys = sorted(k for k in esmc if k in ipid
                  and math.isfinite(esmc[k]) and math.isfinite(ipid[k]))
    a = np.array([esmc[k] for k in keys])
    b = np.array([ipid[k] for k in keys])
    res: dict[str, Any] = {"pairs": len(keys), "median_difference_rad":
                           float(np.median(a - b)) if keys else None,
                           "esmc_lower_in": int(np.sum(a < b)), "p_value": None,
                           "statistic": None, "significant": False,
                           "alternative": "esmc < ipid", "alpha": ALPHA_TEST}
    if len(keys) < 2 or np.all(a == b):
        return res
    test = wilcoxon(a, b, alternative="less")
    res.update(p_value=float(test.pvalue), statistic=float(test.statistic),
               significant=bool(test.pvalue < ALPHA_TEST))
    return res


def _pm(mean: float | None, std: float | None, scale: float = 1.0, fmt: str = ".2f") -> str:
    if mean is None or not math.isfinite(mean):
        return "–"
    s = format(mean * scale, fmt)
    return s + (f" ± {format(std * scale, fmt)}" if std is not None and math.isfinite(std)
                else "")


def heldout_table(stats: Mapping[str, Mapping[str, Any]], test: Mapping[str, Any],
                  tuning: str, seeds: Sequence[int]) -> str:
    """Markdown: per-law table (mean ± std over walks) and the test's verdict."""
    deg = 180.0 / math.pi
    lines = [f"# Held-out comparison (tuning: {tuning})", "",
             (f"Cases: {', '.join(HELDOUT)}; noise seeds {', '.join(map(str, seeds))}. "
              "Mean ± std over the walks of each law."), ""]
    for lo, hi in ((1, 5), (6, 10)):
        lines += ["| controller | walks | success | " + " | ".join(
            f"RMS e{j} [deg]" for j in range(lo, hi + 1)) + " | peak τ [N·m] |",
            "|---|---|---|" + "---|" * (hi - lo + 2)]
        for kind, s in stats.items():
            m = s["rms_error_mean_rad"] or [None] * 10
            sd = s["rms_error_std_rad"] or [None] * 10
            lines.append(f"| {kind} | {s['walks']} | {s['success_rate']:.0%} | " + " | ".join(
                _pm(m[j - 1], sd[j - 1], deg) for j in range(lo, hi + 1))
                + f" | {_pm(s['peak_torque_mean_Nm'], s['peak_torque_std_Nm'], 1, '.0f')} |")
        lines.append("")
    lines += ["| controller | " + " | ".join(f"success {c}" for c in HELDOUT) + " |",
              "|---|" + "---|" * len(HELDOUT)]
    for kind, s in stats.items():
        lines.append(f"| {kind} | " + " | ".join(
            f"{s['per_case_success'].get(c, math.nan):.0%}" for c in HELDOUT) + " |")
    p = test.get("p_value")
    verdict = ("not testable (fewer than 2 pairs or no difference)" if p is None else
               f"p = {p:.3g}: {'significant' if test['significant'] else 'not significant'} "
               f"at {test['alpha']}")
    lines += ["", (f"Wilcoxon signed-rank, paired by (case, seed), mean RMS e1…e10, "
                   f"H1: TDE-iPIDESMC < TDE-iPID: {test['pairs']} pairs, ESMC lower in "
                   f"{test['esmc_lower_in']}, {verdict}."), ""]
    return "\n".join(lines)


def write_heldout_plot(stats: Mapping[str, Mapping[str, Any]], path: Any, tuning: str) -> None:
    """``heldout.png``: RMS error per joint, mean ± std over each law's walks [deg] (left),
    and the success rate per held-out case (right), grouped bars per law."""
    plt = pyplot()
    deg = 180.0 / math.pi
    laws = list(stats)
    width = 0.8 / max(1, len(laws))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12.0, 4.2),
                                   gridspec_kw={"width_ratios": [2.2, 1.0]})
    for i, kind in enumerate(laws):
        s = stats[kind]
        off = (i - (len(laws) - 1) / 2) * width
        m = np.asarray(s["rms_error_mean_rad"] or [np.nan] * 10, float) * deg
        sd = np.asarray(s["rms_error_std_rad"] or [np.nan] * 10, float) * deg
        ax1.bar(np.arange(1, len(m) + 1) + off, m, width, yerr=sd, capsize=2,
                label=f"{kind} ({s['success_rate']:.0%} walk)")
        ax2.bar(np.arange(len(HELDOUT)) + off,
                [s["per_case_success"].get(c, np.nan) for c in HELDOUT], width, label=kind)
    ax1.set_xticks(np.arange(1, 11), [f"e{j}" for j in range(1, 11)])
    ax1.set_ylabel("RMS tracking error [deg]")
    ax1.set_title("held-out walks: RMS error per joint (mean ± std)", fontsize=10)
    ax1.legend(fontsize=8)
    ax2.set_xticks(np.arange(len(HELDOUT)), list(HELDOUT), rotation=25, ha="right")
    ax2.set_ylim(0.0, 1.05)
    ax2.set_ylabel("walk success rate [-]")
    ax2.set_title("success per held-out case", fontsize=10)
    for ax in (ax1, ax2):
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle(f"exocosim compare --heldout (tuning: {tuning})", fontsize=11)
    save_figure(fig, path, dpi=100)

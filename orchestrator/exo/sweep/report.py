"""Aggregate a sweep's rows per (group, x) and plot them: RMS error, success, clean-walk and
fall rate, and steps walked vs x.

Defaults: ``x`` = the first numeric grid quantity (e.g. payload), ``group`` = the first
non-numeric grid quantity (e.g. ``controller.type``); ``[plot] x/group`` in the spec
override them. Writes ``DIR/sweep_table.md`` (Markdown: per (group, x), then per group over
all x, then — for a spec with ``[[cases]]`` — per (group, case)) and ``DIR/sweep_plot.png``;
with cases also ``DIR/sweep_cases.png`` (success and clean-walk rate, mean RMS error per
case).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.cosim.sweep.spec import CASE_PATH, SweepSpec
from orchestrator.exo.figure_files import pyplot, save_figure

__all__ = ["GroupStats", "aggregate", "markdown_table", "plot_axes", "write_sweep_report"]

_NUMERIC = (int, float)


@dataclass(frozen=True, kw_only=True)
class GroupStats:
    """Statistics of the runs at one (group, x).

    Attributes
    ----------
    group, x : value
        Group value (``None`` = no group) and x value.
    n, n_summary, n_fallen : int
        Runs, runs with a summary, fallen runs [-].
    fall_rate : float
        ``n_fallen / n_summary`` [-] (nan without summaries).
    n_success : int
        Runs whose summary says ``walk_success`` [-].
    success_rate : float
        ``n_success`` / runs reporting ``walk_success`` [-] (nan where none reports it).
    n_clean : int
        Runs whose summary says ``clean_walk`` [-].
    clean_rate : float
        ``n_clean`` / runs reporting ``clean_walk`` [-] (nan where none reports it).
    rms_error_mean, rms_error_std : float
        Mean and standard deviation over the runs of the per-run mean RMS joint error [rad].
    max_error : float
        Largest joint error over the runs [rad].
    peak_torque : float
        Largest joint torque over the runs [N·m].
    steps_mean : float
        Mean steps completed [-] (nan where not reported).
    fall_time_mean : float
        Mean fall time of the fallen runs [s] (nan without falls). RMS errors of fallen
        runs cover only the time up to the fall.
    """

    group: Any
    x: Any
    n: int
    n_summary: int
    n_fallen: int
    fall_rate: float
    rms_error_mean: float
    rms_error_std: float
    max_error: float
    peak_torque: float
    steps_mean: float
    fall_time_mean: float
    n_success: int = 0
    success_rate: float = math.nan
    n_clean: int = 0
    clean_rate: float = math.nan


def plot_axes(spec: SweepSpec) -> tuple[str | None, str | None]:
    """The ``(x, group)`` dotted paths of the report (see the module docstring)."""
    x = spec.plot.get("x")
    group = spec.plot.get("group")
    if x is None:
        x = next((p for p, v in spec.grid if all(isinstance(e, _NUMERIC) and
                                                not isinstance(e, bool) for e in v)), None)
    if group is None:
        group = next((p for p, v in spec.grid if p != x and not all(
            isinstance(e, _NUMERIC) for e in v)), None)
    return x, group


def _finite(values: Sequence[Any]) -> list[float]:
    return [float(v) for v in values if isinstance(v, _NUMERIC) and v is not None
            and math.isfinite(float(v))]


def _mean_of(value: Any) -> float | None:
    vals = _finite(value) if isinstance(value, (list, tuple)) else _finite([value])
    return float(np.mean(vals)) if vals else None


def aggregate(rows: Sequence[Mapping[str, Any]], x: str | None,
              group: str | None) -> list[GroupStats]:
    """One :class:`GroupStats` per (group, x) in first-seen order."""
    buckets: dict[tuple[str, str], list[Mapping[str, Any]]] = {}
    keys: dict[tuple[str, str], tuple[Any, Any]] = {}
    for row in rows:
        values = row.get("values") or {}
        g = values.get(group) if group else None
        xv = values.get(x) if x else None
        k = (repr(g), repr(xv))
        buckets.setdefault(k, []).append(row)
        keys[k] = (g, xv)
    stats = []
    for k, rs in buckets.items():
        sums = [r["summary"] for r in rs if r.get("summary")]
        fallen = sum(1 for s in sums if s.get("fallen") is True or s.get("status") == "fallen")
        rms = [m for m in (_mean_of(s.get("rms_error_rad")) for s in sums) if m is not None]
        mx = _finite([max(_finite(s.get("max_error_rad") or []), default=math.nan)
                      for s in sums])
        pk = _finite([max(_finite(s.get("peak_torque_Nm") or []), default=math.nan)
                      for s in sums])
        steps = _finite([s.get("steps_completed") for s in sums])
        t_fall = _finite([s.get("fall_time_s") for s in sums if s.get("fallen") is True])
        judged = [s["walk_success"] for s in sums if isinstance(s.get("walk_success"), bool)]
        clean = [s["clean_walk"] for s in sums if isinstance(s.get("clean_walk"), bool)]
        stats.append(GroupStats(
            group=keys[k][0], x=keys[k][1], n=len(rs), n_summary=len(sums), n_fallen=fallen,
            fall_rate=fallen / len(sums) if sums else math.nan,
            rms_error_mean=float(np.mean(rms)) if rms else math.nan,
            rms_error_std=float(np.std(rms)) if rms else math.nan,
            max_error=max(mx) if mx else math.nan, peak_torque=max(pk) if pk else math.nan,
            steps_mean=float(np.mean(steps)) if steps else math.nan,
            fall_time_mean=float(np.mean(t_fall)) if t_fall else math.nan,
            n_success=sum(judged), success_rate=sum(judged) / len(judged) if judged else math.nan,
            n_clean=sum(clean), clean_rate=sum(clean) / len(clean) if clean else math.nan))
    return stats


def _fmt(v: float, f: str) -> str:
    return "–" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, f)


def markdown_table(stats: Sequence[GroupStats], x: str | None, group: str | None) -> str:
    """A Markdown table of ``stats`` (errors in degrees at this edge)."""
    head = [group or "group", x or "x", "runs", "with summary", "fell", "fall rate",
            "success rate", "clean rate",
            "mean RMS error [deg]", "± std [deg]", "max error [deg]", "peak torque [N·m]",
            "mean steps", "mean fall time [s]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for s in stats:
        lines.append("| " + " | ".join([
            str(s.group), "all" if x is None else str(s.x), str(s.n), str(s.n_summary), str(s.n_fallen),
            _fmt(s.fall_rate, ".2f"), _fmt(s.success_rate, ".2f"), _fmt(s.clean_rate, ".2f"),
            _fmt(math.degrees(s.rms_error_mean), ".3f"),
            _fmt(math.degrees(s.rms_error_std), ".3f"), _fmt(math.degrees(s.max_error), ".2f"),
            _fmt(s.peak_torque, ".1f"), _fmt(s.steps_mean, ".1f"),
            _fmt(s.fall_time_mean, ".2f")]) + " |")
    return "\n".join(lines) + "\n"


def write_sweep_report(spec: SweepSpec, rows: Sequence[Mapping[str, Any]],
                       out_dir: Path) -> list[Path]:
    """Write ``sweep_table.md`` and (with a numeric x) ``sweep_plot.png``; returns the paths."""
    x, group = plot_axes(spec)
    rows = sorted(rows, key=lambda r: r.get("index", 0))
    stats = aggregate(rows, x, group)
    out_dir = Path(out_dir)
    table = out_dir / "sweep_table.md"
    text = markdown_table(stats, x, group)
    if x is not None and group is not None:  # totals per group over every x
        text += "\n" + markdown_table(aggregate(rows, None, group), None, group)
    by_case = aggregate(rows, CASE_PATH, group) if spec.cases else []
    if by_case and x != CASE_PATH:
        text += "\n" + markdown_table(by_case, CASE_PATH, group)
    table.write_text(text, encoding="utf-8")
    written = [table]
    if by_case and any(s.n_summary for s in by_case):
        written.append(_plot_cases(by_case, group, out_dir / "sweep_cases.png"))
    if x == CASE_PATH:  # categorical x: the bars of sweep_cases.png, no line plot
        return written
    if x is None or not any(s.n_summary for s in stats):
        return written
    plt = pyplot()
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(14, 4))
    groups = list(dict.fromkeys(repr(s.group) for s in stats))
    for g in groups:
        ss = sorted((s for s in stats if repr(s.group) == g), key=lambda s: s.x)
        xs = [s.x for s in ss]
        label = str(ss[0].group) if group else None
        ax1.errorbar(xs, [math.degrees(s.rms_error_mean) for s in ss],
                     yerr=[math.degrees(s.rms_error_std) for s in ss], marker="o",
                     capsize=3, label=label)
        line, = ax2.plot(xs, [s.success_rate for s in ss], marker="o",
                         label=f"{label}: success" if label else "success")
        ax2.plot(xs, [s.clean_rate for s in ss], marker="s", linestyle=":",
                 color=line.get_color(), label=f"{label}: clean" if label else "clean")
        ax2.plot(xs, [s.fall_rate for s in ss], marker="x", linestyle="--",
                 color=line.get_color(), label=f"{label}: fall" if label else "fall")
        ax3.plot(xs, [s.steps_mean for s in ss], marker="o", label=label)
    ax1.set_xlabel(x)
    ax1.set_ylabel("mean RMS joint error [deg]")
    means = [s.rms_error_mean for s in stats if math.isfinite(s.rms_error_mean)
             and s.rms_error_mean > 0]
    if means and max(means) / min(means) > 20.0:
        ax1.set_yscale("log")
    ax2.set_xlabel(x)
    ax2.set_ylabel("success (—), clean (···) and fall rate (- -) [-]")
    ax2.set_ylim(-0.05, 1.05)
    ax3.set_xlabel(x)
    ax3.set_ylabel("mean steps completed [-]")
    for ax in (ax1, ax2, ax3):
        ax.grid(True, alpha=0.3)
        if group:
            ax.legend(title=group, fontsize=8)
    n = sum(s.n for s in stats)
    fig.suptitle(f"sweep: {n} runs ({spec.count} draw{'s' if spec.count != 1 else ''} per "
                 "point, common random numbers)")
    written.append(save_figure(fig, out_dir / "sweep_plot.png", dpi=100))
    return written


def _plot_cases(stats: Sequence[GroupStats], group: str | None, png: Path) -> Path:
    """Grouped bars per case: success rate with the clean-walk rate hatched inside it and the
    fall rate as a marker (left), mean RMS joint error (right)."""
    plt = pyplot()
    cases = list(dict.fromkeys(str(s.x) for s in stats))
    groups = list(dict.fromkeys(repr(s.group) for s in stats))
    width = 0.8 / max(1, len(groups))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(max(8.0, 1.1 * len(cases) * 2), 4.8))
    for i, g in enumerate(groups):
        ss = {str(s.x): s for s in stats if repr(s.group) == g}
        xs = np.arange(len(cases)) + (i - (len(groups) - 1) / 2) * width
        label = str(next(iter(ss.values())).group) if group else None
        # one colour per group on both panels (the hatched bars would advance the cycle)
        colour = f"C{i % 10}"
        ax1.bar(xs, [ss[c].success_rate if c in ss else np.nan for c in cases], width,
                label=label, color=colour)
        ax1.bar(xs, [ss[c].clean_rate if c in ss else np.nan for c in cases], width,
                fill=False, hatch="///", edgecolor="black", linewidth=0.0,
                label="clean" if i == 0 else None)
        ax1.plot(xs, [ss[c].fall_rate if c in ss else np.nan for c in cases], "v",
                 color=colour, markeredgecolor="black", label="fall" if i == 0 else None)
        ax2.bar(xs, [math.degrees(ss[c].rms_error_mean) if c in ss else np.nan
                     for c in cases], width, label=label, color=colour)
    for ax, ylabel in ((ax1, "success (bar), clean (hatched), fall (▼) rate [-]"),
                       (ax2, "mean RMS joint error [deg]")):
        ax.set_xticks(np.arange(len(cases)), cases, rotation=30, ha="right")
        ax.set_ylabel(ylabel)
        ax.grid(True, axis="y", alpha=0.3)
        if group:
            ax.legend(title=group, fontsize=8, ncol=len(groups), loc="lower center",
                      bbox_to_anchor=(0.5, 1.0), frameon=False)
    ax1.set_ylim(0.0, 1.05)
    fig.suptitle(f"sweep by case: {sum(s.n for s in stats)} runs")
    return save_figure(fig, png, dpi=100)

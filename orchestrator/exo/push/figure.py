"""The push-capacity polar plot: one panel per preset and load, one line per law and step
adjustment, the capacity [N·s] along each push direction."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from orchestrator.exo.push.capacity import DIRECTIONS, CellResult, PushSetup

__all__ = ["polar_figure", "write_polar_figure"]


def write_polar_figure(results: Sequence[CellResult], setup: PushSetup, path: Path,
                       target_Ns: float | None = 40.0) -> Path:
    """Write :func:`polar_figure` to ``path`` (PNG) and return it."""
    import matplotlib.pyplot as plt
    fig = polar_figure(results, setup, target_Ns)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def polar_figure(results: Sequence[CellResult], setup: PushSetup,
                 target_Ns: float | None = 40.0) -> Any:
    """The polar plot (a matplotlib Figure); a dashed circle marks ``target_Ns`` [N·s]
    (``None``: none). Directions are drawn where they push (forward up, left to the
    left); a lower bound (the largest impulse tried survived) is drawn at that impulse
    with an open marker. Each law × step adjustment has one colour in every panel."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # forward up (north), left to the left: counter-clockwise from north
    angle = {d: float(np.arctan2(v[1], v[0]) % (2.0 * np.pi)) for d, v in DIRECTIONS.items()}
    panels = list(dict.fromkeys((r.cell.actuators, r.cell.load) for r in results))
    ncols = min(2, len(panels))
    nrows = -(-len(panels) // ncols)
    fig, axes = plt.subplots(nrows, ncols, subplot_kw={"projection": "polar"},
                             figsize=(4.6 * ncols, 4.2 * nrows + 0.9), squeeze=False)
    r_max = setup.max_impulse
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    # one colour per (law, step adjustment) in every panel (not the axes' colour cycle,
    # which the open "at least" markers would advance)
    styles = list(dict.fromkeys((r.cell.law, r.cell.step_adjust) for r in results))
    for ax, (act, load) in zip(axes.flat, panels):
        ax.set_theta_zero_location("N")
        ax.set_theta_direction(1)
        lines = list(dict.fromkeys((r.cell.law, r.cell.step_adjust) for r in results
                                   if (r.cell.actuators, r.cell.load) == (act, load)))
        for law, adj in lines:
            cells = [r for r in results if (r.cell.actuators, r.cell.load, r.cell.law,
                                            r.cell.step_adjust) == (act, load, law, adj)]
            cells.sort(key=lambda r: angle[r.cell.direction])
            th = [angle[r.cell.direction] for r in cells]
            v = [r.capacity_Ns(setup) for r in cells]
            colour = f"C{styles.index((law, adj)) % 10}"
            ax.plot(th + th[:1], v + v[:1], "-" if adj else "--", marker="o", color=colour,
                    label=f"{law}, steps {'on' if adj else 'off'}")
            for r, t_, v_ in zip(cells, th, v):
                if r.search.at_least:
                    ax.plot([t_], [v_], "o", color=colour, mfc="white", mec=colour)
        if target_Ns is not None:
            t = np.linspace(0.0, 2.0 * np.pi, 181)
            ax.plot(t, np.full_like(t, target_Ns), ":", color="0.4", lw=1.0,
                    label=f"target {target_Ns:g} N·s")
        ax.set_xticks([angle[d] for d in DIRECTIONS], list(DIRECTIONS))
        ax.set_thetalim(0.0, 2.0 * np.pi)
        ax.set_ylim(0.0, r_max)
        ax.set_rlabel_position(112.5)
        ax.tick_params(axis="y", labelsize=7)
        ax.set_title(f"{act}, {load:g} kg load", fontsize=10)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=8)
    fig.suptitle(f"Push capacity [N·s] ({setup.duration:g} s push at t = {setup.push_time:g} s, "
                 "survived = walk_success)", fontsize=10)
    fig.subplots_adjust(left=0.06, right=0.94, bottom=0.9 / fig.get_figheight() + 0.04,
                        top=0.9, wspace=0.35, hspace=0.35)
    return fig

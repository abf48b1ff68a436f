"""The push-capacity polar plot (orchestrator.exo.push.figure)."""

from __future__ import annotations

import matplotlib.pyplot as plt

from orchestrator.exo.push.bisection import Bisection
from orchestrator.exo.push.capacity import DIRECTIONS, Cell, CellResult, PushSetup
from orchestrator.exo.push.figure import polar_figure


def _result(law: str, actuators: str, adjust: bool, direction: str, survived_max: bool
            ) -> CellResult:
    """A finished bisection: the largest force survived (a lower bound), or a bracket."""
    b = Bisection(f_max=800.0, tol=50.0)
    if survived_max:
        b.record(800.0, True)
    else:
        b.record(800.0, False)
        b.record(400.0, True)
        b.record(600.0, False)
        b.record(500.0, True)
    return CellResult(cell=Cell(law=law, actuators=actuators, load=0.0, step_adjust=adjust,
                                direction=direction), search=b)


def test_each_line_has_one_colour_in_every_panel():
    """A law × step-adjustment line has the same colour in both presets' panels, also when
    one panel draws open "at least" markers (which once advanced the colour cycle, so the
    second panel's lines no longer matched the legend)."""
    results = [_result(law, act, adj, d, act == "harmonic-drive" and d == "forward")
               for act in ("ideal", "harmonic-drive") for law in ("pid", "tde-ipidesmc")
               for adj in (False, True) for d in DIRECTIONS]
    fig = polar_figure(results, PushSetup())
    try:
        colours = []
        for ax in fig.axes[:2]:
            colours.append({ln.get_label(): ln.get_color() for ln in ax.get_lines()
                            if not ln.get_label().startswith(("_", "target"))})
        assert len(colours[0]) == 4 and colours[0] == colours[1]
        assert len(set(colours[0].values())) == 4
    finally:
        plt.close(fig)

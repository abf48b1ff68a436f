"""Push capacity: the largest pelvis impulse a walk survives, per law, direction and load.

:mod:`.bisection` is the search over one cell's push force (pure); :mod:`.capacity` lays
out the cells, runs each bisection round's walks on Dask (the sweep machinery of
:mod:`orchestrator.exo.sweep`) and writes the table and JSON; :mod:`.figure` draws the
polar plot.
"""

from orchestrator.exo.push.bisection import Bisection
from orchestrator.exo.push.capacity import (
    DIRECTIONS,
    Cell,
    CellResult,
    PushSetup,
    cells_of,
    push_capacity,
    write_results,
)
from orchestrator.exo.push.figure import write_polar_figure

__all__ = ["DIRECTIONS", "Bisection", "Cell", "CellResult", "PushSetup", "cells_of",
           "push_capacity", "write_polar_figure", "write_results"]

"""Build ``ExoPlant3.fmu``, the FMI 3.0 plant, from the repo's sources
(``python -m plant_fmu.build3``).

The same sources, packages, requirements and variable table as ``ExoPlant.fmu``
(:mod:`plant_fmu.build`), built by pythonfmu3 through :mod:`fmukit.build` with the slave
:class:`plant_fmu.fmu3.ExoPlant3Slave` (arrays where FMI 2 has ``name[i]``).
"""

from __future__ import annotations

import dataclasses
import sys

from fmukit import build as kit
from plant_fmu.build import SLAVE_MODULE, SPEC

__all__ = ["SLAVE_MODULE3", "SPEC3", "build_fmu", "main"]

SLAVE_MODULE3 = f"{SLAVE_MODULE}3"
"""Module name of the slave script inside the FMI 3 FMU."""

SPEC3 = dataclasses.replace(SPEC, name="ExoPlant3", cli="plant_fmu.build3",
                            slave="plant_fmu.fmu3:ExoPlant3Slave", script=SLAVE_MODULE3,
                            fmi_version=3)
"""What ``ExoPlant3.fmu`` is built from."""


build_fmu, main = kit.entry_points(SPEC3)


if __name__ == "__main__":
    sys.exit(main())

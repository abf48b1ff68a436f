"""Build ``ExoPlant.fmu`` from the repo's sources (``python -m plant_fmu.build``).

The FMU carries the thin slave script :data:`SLAVE_MODULE` (imports
:class:`plant_fmu.fmu.ExoPlantSlave`; a name unlikely to clash with other FMUs' modules in one
process), the whole ``plant_fmu`` package and the ``fmukit`` package as project files, a
``requirements.txt`` naming the Python packages the host interpreter must provide, and the
source stamp of :mod:`fmukit.build`.
"""

from __future__ import annotations

import sys
from pathlib import Path

from fmukit import build as kit
from plant_fmu.fmu_variables import TABLE

__all__ = ["REQUIREMENTS", "SLAVE_MODULE", "SPEC", "build_fmu", "main"]

SLAVE_MODULE = "exocosim_exoplant_slave"
"""Module name of the slave script inside the FMU."""

REQUIREMENTS = "dartpy==6.20.0\nnumpy>=1.26\n"
"""Python packages the host interpreter needs (pythonfmu itself is bundled)."""

SPEC = kit.FmuSpec(name="ExoPlant", cli="plant_fmu.build", slave="plant_fmu.fmu:ExoPlantSlave",
                   script=SLAVE_MODULE, root=Path(__file__).resolve().parents[1],
                   packages=("plant_fmu",), requirements=REQUIREMENTS, table=TABLE)
"""What ``ExoPlant.fmu`` is built from."""


build_fmu, main = kit.entry_points(SPEC)


if __name__ == "__main__":
    sys.exit(main())

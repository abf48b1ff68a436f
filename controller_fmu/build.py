"""Build ``ExoController.fmu`` from the repo's sources (``python -m controller_fmu.build``).

The FMU carries the thin slave script :data:`SLAVE_MODULE` (imports
:class:`controller_fmu.fmu.ExoControllerSlave`), the packages it imports (:data:`PACKAGES`,
of ``plant_fmu`` only the nominal model is used: parameters, kinematics; DART is never
imported), the ``fmukit`` package, a ``requirements.txt`` and the source stamp of
:mod:`fmukit.build`.
"""

from __future__ import annotations

import sys
from pathlib import Path

from controller_fmu.variables import TABLE, UNITS
from fmukit import build as kit

__all__ = ["PACKAGES", "REQUIREMENTS", "SLAVE_MODULE", "SPEC", "build_fmu", "main"]

SLAVE_MODULE = "exocosim_exocontroller_slave"
"""Module name of the slave script inside the FMU."""

REQUIREMENTS = "numpy>=1.26\nscipy>=1.11\n"
"""Python packages the host interpreter needs (pythonfmu itself is bundled)."""

PACKAGES = ("controller_fmu", "controller", "confcheck", "plant_fmu")
"""Our packages bundled as project files (with ``fmukit``)."""

SPEC = kit.FmuSpec(name="ExoController", cli="controller_fmu.build",
                   slave="controller_fmu.fmu:ExoControllerSlave", script=SLAVE_MODULE,
                   root=Path(__file__).resolve().parents[1], packages=PACKAGES,
                   requirements=REQUIREMENTS, table=TABLE, units=UNITS, variable_step=False)
"""What ``ExoController.fmu`` is built from."""


build_fmu, main = kit.entry_points(SPEC)


if __name__ == "__main__":
    sys.exit(main())

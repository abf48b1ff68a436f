"""Build ``ExoController3.fmu``, the FMI 3.0 controller, from the repo's sources
(``python -m controller_fmu.build3``).

The same packages, requirements, units and variable table as ``ExoController.fmu``
(:mod:`controller_fmu.build`), built by pythonfmu3 through :mod:`fmukit.build` with the
slave :class:`controller_fmu.fmu3.ExoController3Slave`.
"""

from __future__ import annotations

import dataclasses
import sys

from controller_fmu.build import SLAVE_MODULE, SPEC
from fmukit import build as kit

__all__ = ["SLAVE_MODULE3", "SPEC3", "build_fmu", "main"]

SLAVE_MODULE3 = f"{SLAVE_MODULE}3"
"""Module name of the slave script inside the FMI 3 FMU."""

SPEC3 = dataclasses.replace(SPEC, name="ExoController3", cli="controller_fmu.build3",
                            slave="controller_fmu.fmu3:ExoController3Slave",
                            script=SLAVE_MODULE3, fmi_version=3)
"""What ``ExoController3.fmu`` is built from."""


build_fmu, main = kit.entry_points(SPEC3)


if __name__ == "__main__":
    sys.exit(main())

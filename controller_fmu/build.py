"""Build ``ExoController.fmu`` with pythonfmu (``python -m controller_fmu.build``).

The FMU carries the thin slave script :data:`SLAVE_MODULE` (a copy of
:mod:`controller_fmu.slave_module`), the packages it imports (``controller_fmu``,
``controller``, ``confcheck`` and ``plant_fmu``, of which the controller uses the nominal
model: parameters, kinematics, the pythonfmu workarounds; DART is never imported) and a
``requirements.txt``. The modelDescription is completed by the plant's
:func:`plant_fmu.model_description.complete_model_description` with this FMU's table.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from controller_fmu.variables import VARIABLES
from plant_fmu.model_description import UNITS, build_with_pythonfmu

__all__ = ["PACKAGES", "REQUIREMENTS", "SLAVE_MODULE", "UNITS_CONTROLLER", "build_fmu", "main"]

SLAVE_MODULE = "exocosim_exocontroller_slave"
"""Module name of the slave script inside the FMU."""

REQUIREMENTS = "numpy>=1.26\nscipy>=1.11\n"
"""Python packages the host interpreter needs (pythonfmu itself is bundled)."""

PACKAGES = ("controller_fmu", "controller", "confcheck", "plant_fmu")
"""Our packages bundled as project files."""

UNITS_CONTROLLER: dict[str, dict[str, int]] = {
    **UNITS, "rad/(s.N.m)": {"kg": -1, "m": -2, "s": 1, "rad": 1}, "1/s": {"s": -1}}
"""The plant's units plus the stabiliser's admittance gain."""

_ROOT = Path(__file__).resolve().parents[1]


def build_fmu(dest: str | Path = "dist") -> Path:
    """Build ``ExoController.fmu`` into the directory ``dest`` and return its path.

    Raises
    ------
    OSError
        ``dest`` cannot be written.
    """
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="exocontroller_build_") as tmp:
        work = Path(tmp)
        script = work / f"{SLAVE_MODULE}.py"
        shutil.copy2(_ROOT / "controller_fmu" / "slave_module.py", script)
        files: list[Path] = []
        for name in PACKAGES:
            pkg = work / name
            shutil.copytree(_ROOT / name, pkg,
                            ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
            files.append(pkg)
        req = work / "requirements.txt"
        req.write_text(REQUIREMENTS)
        return build_with_pythonfmu(script, work, dest, [*files, req], variables=VARIABLES,
                                    units=UNITS_CONTROLLER, variable_step=False)


def main(argv: list[str] | None = None) -> int:
    """Command line: build the FMU and print its path."""
    parser = argparse.ArgumentParser(prog="python -m controller_fmu.build",
                                     description="Build dist/ExoController.fmu")
    parser.add_argument("--dest", default="dist", help="output directory (default: dist)")
    args = parser.parse_args(argv)
    print(build_fmu(args.dest))
    return 0


if __name__ == "__main__":
    sys.exit(main())

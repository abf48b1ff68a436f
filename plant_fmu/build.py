"""Build ``ExoPlant.fmu`` with pythonfmu from the repo's sources (``python -m plant_fmu.build``).

The FMU carries the slave script (a copy of the thin :mod:`plant_fmu.slave_module`, which
imports :class:`plant_fmu.fmu.ExoPlantSlave`, named :data:`SLAVE_MODULE`, a name unlikely to
clash with other FMUs' modules in one process), the
whole ``plant_fmu`` package as project files and a ``requirements.txt`` naming the Python
packages the host interpreter must provide. The modelDescription is completed by
:func:`plant_fmu.model_description.complete_model_description`.
"""

from __future__ import annotations

import argparse
import shutil
import sys
import tempfile
from pathlib import Path

from plant_fmu.model_description import build_with_pythonfmu

__all__ = ["REQUIREMENTS", "SLAVE_MODULE", "build_fmu", "main"]

SLAVE_MODULE = "exocosim_exoplant_slave"
"""Module name of the slave script inside the FMU."""

REQUIREMENTS = "dartpy==6.20.0\nnumpy>=1.26\n"
"""Python packages the host interpreter needs (pythonfmu itself is bundled)."""

_PACKAGE = Path(__file__).resolve().parent


def build_fmu(dest: str | Path = "dist") -> Path:
    """Build ``ExoPlant.fmu`` into the directory ``dest`` and return its path.

    Raises
    ------
    OSError
        ``dest`` cannot be written.
    """
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="exoplant_build_") as tmp:
        work = Path(tmp)
        script = work / f"{SLAVE_MODULE}.py"
        shutil.copy2(_PACKAGE / "slave_module.py", script)
        pkg = work / "plant_fmu"
        shutil.copytree(_PACKAGE, pkg, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        req = work / "requirements.txt"
        req.write_text(REQUIREMENTS)
        return build_with_pythonfmu(script, work, dest, [pkg, req])


def main(argv: list[str] | None = None) -> int:
    """Command line: build the FMU and print its path."""
    parser = argparse.ArgumentParser(prog="python -m plant_fmu.build",
                                     description="Build dist/ExoPlant.fmu")
    parser.add_argument("--dest", default="dist", help="output directory (default: dist)")
    args = parser.parse_args(argv)
    print(build_fmu(args.dest))
    return 0


if __name__ == "__main__":
    sys.exit(main())

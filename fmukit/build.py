"""One builder for the kit's FMUs, with a source stamp that tells a stale FMU from a fresh one.

An :class:`FmuSpec` names what goes into an FMU: the slave class, the module name of the
slave script, the packages packed as project files (the kit itself always among them, so the
FMU is self-contained), the ``requirements.txt`` text, the variable and unit tables.
:func:`build_fmu` writes the thin slave script (:func:`slave_script`), packs
:meth:`FmuSpec.files` and stores :func:`source_hash` of exactly those files in the FMU as
:data:`STAMP` (``resources/fmukit_stamp.txt``). :func:`is_stale` compares that stamp with the
hash of the current sources: content, not modification times, decides.

pythonfmu 0.7's ``findClass`` re-executes the slave script at every ``fmi2Instantiate`` and
keeps every class it finds alive, so the script only *imports* the slave class (the same
object every time, from ``sys.modules``); it also ``Py_DECREF``\\ s the script's borrowed
dict once per instantiation, so the script adds that count back when it runs
(:func:`fmukit.pythonfmu_workarounds.balance_decref`; the first import runs it twice for one
``findClass``: one surplus count, which only keeps the dict alive until exit).
"""

from __future__ import annotations

import argparse
import hashlib
import tempfile
import zipfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from fmukit.arrays import array_view
from fmukit.model_description import UNITS, build_with_pythonfmu
from fmukit.model_description3 import build_with_pythonfmu3
from fmukit.variables import VariableTable

__all__ = ["STAMP", "FmuSpec", "build_fmu", "entry_points", "is_stale", "read_stamp",
           "slave_script", "source_hash"]

STAMP = "resources/fmukit_stamp.txt"
"""Archive name of the source stamp (``sha256:<hex>``)."""

_KIT = Path(__file__).resolve().parent
_SKIP_DIRS = {"__pycache__"}
_SKIP_SUFFIXES = {".pyc"}


@dataclass(frozen=True, kw_only=True)
class FmuSpec:
    """What one FMU is built from.

    Attributes
    ----------
    name : str
        Model identifier, the FMU's file stem (the slave's ``MODEL_NAME``).
    cli : str
        The build module (``python -m <cli>``).
    slave : str
        ``module:Class`` of the slave (``plant_fmu.fmu:ExoPlantSlave``).
    script : str
        Module name of the slave script in the FMU (unlikely to clash with other FMUs').
    root : pathlib.Path
        Directory holding the packages.
    packages : tuple of str
        Our packages packed as project files (the kit is added).
    requirements : str
        ``requirements.txt``: what the host interpreter must provide (pythonfmu is bundled).
    table : VariableTable
    units : mapping
        Unit name -> SI base-unit exponents; must cover every Real's unit.
    variable_step : bool
        ``canHandleVariableCommunicationStepSize``.
    fmi_version : int
        2 (pythonfmu, :mod:`fmukit.fmi2`) or 3 (pythonfmu3, :mod:`fmukit.fmi3`; the slave
        class is then an ``Fmi3Slave``).
    """

    name: str
    cli: str
    slave: str
    script: str
    root: Path
    packages: tuple[str, ...]
    requirements: str
    table: VariableTable
    units: Mapping[str, Mapping[str, int]] = field(default_factory=lambda: dict(UNITS))
    variable_step: bool = True
    fmi_version: int = 2

    def package_dirs(self) -> list[Path]:
        """Directory of every packed package, the kit's last (unless listed)."""
        dirs = [self.root / name for name in self.packages]
        return dirs if "fmukit" in self.packages else [*dirs, _KIT]

    def files(self) -> dict[str, bytes]:
        """Every packed file by its path under ``resources/`` (the stamp's input)."""
        names = tuple(p.name for p in self.package_dirs())
        out = {f"{self.script}.py": slave_script(self.slave, self.fmi_version,
                                                 names).encode("utf-8"),
               "requirements.txt": self.requirements.encode("utf-8")}
        for pkg in self.package_dirs():
            for path in sorted(pkg.rglob("*")):
                rel = path.relative_to(pkg.parent)
                if (path.is_file() and not _SKIP_DIRS & set(rel.parts)
                        and path.suffix not in _SKIP_SUFFIXES):
                    out[rel.as_posix()] = path.read_bytes()
        return out


def slave_script(slave: str, fmi_version: int = 2, packages: Sequence[str] = ()) -> str:
    """Source of the thin slave script that imports ``module:Class`` (module docstring).

    For FMI 3 the script defines the class it exports, ``class Class(_Class, Fmi3Slave)``:
    pythonfmu3's loader finds the slave class by reading the script for a ``class`` line
    naming ``Fmi3Slave`` (it imports the module once, so the class is made once). When the
    import fails because one of the packed ``packages`` was imported before from another
    FMU's resources that are gone since (a process that freed ``ExoPlant.fmu`` and loads
    ``ExoPlant3.fmu``: their packages have the same names), the stale modules are dropped
    and the import retried from this FMU's resources."""
    module, cls = slave.split(":")
    alias = f"_{cls}" if fmi_version == 3 else cls
    fresh = (f"try:\n    from {module} import {cls} as {alias}\n"
             "except ImportError:  # a packed package imported from since-deleted resources\n"
             "    for _name in [_n for _n, _m in list(_sys.modules.items())\n"
             f"                  if _n.split('.')[0] in {tuple(packages)!r}\n"
             "                  and not _os.path.exists(getattr(_m, '__file__', None) or '')]:\n"
             "        del _sys.modules[_name]\n"
             f"    from {module} import {cls} as {alias}\n\n")
    head = "import os as _os\nimport sys as _sys\n\n"
    if fmi_version == 3:
        return (f'"""Slave module of this FMU (written by fmukit.build): exports {cls}."""\n\n'
                f"{head}from pythonfmu3 import Fmi3Slave\n\n{fresh}"
                f'__all__ = ["{cls}"]\n\n\n'
                f"class {cls}(_{cls}, Fmi3Slave):\n"
                f'    """{cls} of :mod:`{module}` (named here for pythonfmu3\'s loader)."""\n')
    return (f'"""Slave module of this FMU (written by fmukit.build): imports {cls}."""\n\n'
            f"{head}{fresh}"
            "from fmukit.pythonfmu_workarounds import balance_decref as _balance_decref\n\n"
            f'__all__ = ["{cls}"]\n\n'
            "_balance_decref(globals())  # findClass Py_DECREFs this module's borrowed dict\n")


def source_hash(files: Mapping[str, bytes]) -> str:
    """``sha256:<hex>`` over the names and contents of ``files`` (order-independent)."""
    h = hashlib.sha256()
    for name in sorted(files):
        data = files[name]
        h.update(f"{name}\0{len(data)}\0".encode())
        h.update(data)
    return f"sha256:{h.hexdigest()}"


def read_stamp(fmu: str | Path) -> str | None:
    """The source stamp stored in the FMU ``fmu``, or None (no stamp, not an FMU)."""
    try:
        with zipfile.ZipFile(fmu) as z:
            return z.read(STAMP).decode("utf-8").strip()
    except (OSError, KeyError, zipfile.BadZipFile, UnicodeDecodeError):
        return None


def is_stale(fmu: str | Path, files: Mapping[str, bytes]) -> bool:
    """True when ``fmu`` is missing or its stamp differs from :func:`source_hash` of
    ``files`` (:meth:`FmuSpec.files` of the current sources)."""
    return read_stamp(fmu) != source_hash(files)


def build_fmu(spec: FmuSpec, dest: str | Path = "dist") -> Path:
    """Build the FMU of ``spec`` into the directory ``dest`` and return its path.

    Raises
    ------
    OSError
        ``dest`` cannot be written.
    """
    dest = Path(dest)
    dest.mkdir(parents=True, exist_ok=True)
    files = spec.files()
    with tempfile.TemporaryDirectory(prefix=f"{spec.script}_build_") as tmp:
        work = Path(tmp)
        for name, data in files.items():
            path = work / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(data)
        script = work / f"{spec.script}.py"
        top = sorted({work / Path(name).parts[0] for name in files} - {script})
        stamp = f"{source_hash(files)}\n".encode()
        if spec.fmi_version == 3:
            return build_with_pythonfmu3(script, work, dest, top,
                                         variables=array_view(spec.table), units=spec.units,
                                         variable_step=spec.variable_step,
                                         extra={STAMP: stamp})
        return build_with_pythonfmu(script, work, dest, top, variables=spec.table.variables,
                                    units=spec.units, variable_step=spec.variable_step,
                                    extra={STAMP: stamp})


def entry_points(spec: FmuSpec) -> tuple[Callable[[str | Path], Path],
                                         Callable[[Sequence[str] | None], int]]:
    """``build_fmu(dest="dist") -> Path`` and the command line ``main(argv=None) -> int``
    (``--dest``; prints the FMU's path) of one FMU's build module."""

    def build(dest: str | Path = "dist") -> Path:
        return build_fmu(spec, dest)

    def main(argv: Sequence[str] | None = None) -> int:
        parser = argparse.ArgumentParser(prog=f"python -m {spec.cli}",
                                         description=f"Build dist/{spec.name}.fmu")
        parser.add_argument("--dest", default="dist", help="output directory (default: dist)")
        print(build(parser.parse_args(argv).dest))
        return 0

    build.__doc__ = (f"Build ``{spec.name}.fmu`` into the directory ``dest`` and return its "
                     "path (``OSError`` if ``dest`` cannot be written).")
    main.__doc__ = f"Command line ``python -m {spec.cli}``: build the FMU, print its path."
    build.__name__, main.__name__ = "build_fmu", "main"
    return build, main

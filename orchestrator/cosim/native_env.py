"""The environment a native (C) FMI host needs to run a Python-based FMU of this machine.

A pythonfmu or pythonfmu3 FMU's binary embeds the CPython of the machine that runs it but has
no ``DT_NEEDED`` entry on ``libpython`` (so that it can live inside a Python host that
already holds one). A host that is not Python must therefore provide, before it
``dlopen``\\ s the binary:

- ``LD_PRELOAD=<libpython3.X.so.1.0>``: the interpreter's symbols (``LD_LIBRARY_PATH``
  alone does not help: nothing asks for the library);
- ``PYTHONHOME=<sys.base_prefix>``: where that interpreter finds its standard library;
- ``PYTHONPATH=<site-packages>``: where the FMU's ``requirements.txt`` packages (dartpy,
  numpy …) are installed; the FMU puts its own ``resources/`` on ``sys.path`` itself.

:func:`native_host_env` computes the three for the running interpreter;
``exocosim fmu-env`` prints them as ``export`` lines.
"""

from __future__ import annotations

import os
import shlex
import site
import sys
import sysconfig

__all__ = ["NativeEnvError", "export_lines", "native_host_env"]


class NativeEnvError(RuntimeError):
    """This interpreter cannot serve a native host (no shared ``libpython``).

    Attributes
    ----------
    reason : str
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)

    def __reduce__(self) -> tuple[type, tuple[str]]:
        """Pickle with the constructor's argument."""
        return (type(self), (self.reason,))


def _libpython() -> str:
    """The shared libpython of this interpreter (its SONAME file, e.g. ``…so.1.0``)."""
    dirs = [d for d in (sysconfig.get_config_var("LIBDIR"),
                        sysconfig.get_config_var("LIBPL")) if d]
    names = [n for n in (sysconfig.get_config_var("INSTSONAME"),
                         sysconfig.get_config_var("LDLIBRARY")) if n and ".so" in n]
    if sysconfig.get_config_var("Py_ENABLE_SHARED"):
        for d in dirs:
            for n in names:
                if os.path.isfile(os.path.join(d, n)):
                    return os.path.join(d, n)
    raise NativeEnvError(
        f"this Python ({sys.executable}) has no shared libpython "
        f"(Py_ENABLE_SHARED = {sysconfig.get_config_var('Py_ENABLE_SHARED')}); a native "
        "host cannot run Python-based FMUs with it: use a Python built with --enable-shared")


def native_host_env() -> dict[str, str]:
    """``LD_PRELOAD``, ``PYTHONHOME`` and ``PYTHONPATH`` for a native host (module docstring).

    Raises
    ------
    NativeEnvError
        The interpreter has no shared ``libpython``.
    """
    paths = [*site.getsitepackages(), site.getusersitepackages()]
    seen: list[str] = []
    for p in paths:
        if os.path.isdir(p) and p not in seen:
            seen.append(p)
    return {"LD_PRELOAD": _libpython(), "PYTHONHOME": sys.base_prefix,
            "PYTHONPATH": os.pathsep.join(seen)}


def export_lines(env: dict[str, str]) -> list[str]:
    """``export NAME=value`` shell lines (values quoted for POSIX shells)."""
    return [f"export {k}={shlex.quote(v)}" for k, v in env.items()]

"""Workarounds for pythonfmu 0.7's reference-count defects, shared by both FMUs.

docs/plant.md, "pythonfmu 0.7 defects and the workarounds here": pythonfmu's C++ ``findClass``
``Py_DECREF``\\ s the borrowed slave-module dict at every instantiation, and on any Python
exception it drops its references to the instance, class and log queue and drops them again
in ``fmi2FreeInstance``. :func:`balance_decref` adds the missing count back with
``Py_IncRef`` (an ownerless reference: the object is leaked, never freed early);
:func:`guarded` routes every exception of an FMI entry point through the slave's
``_on_error`` (which logs it and balances the references) before it reaches pythonfmu.
Imports nothing but the standard library.
"""

from __future__ import annotations

import ctypes
import functools
from collections.abc import Callable
from typing import Any, TypeVar

__all__ = ["balance_decref", "guarded"]

_F = TypeVar("_F", bound=Callable[..., Any])

_Py_IncRef = ctypes.pythonapi.Py_IncRef
_Py_IncRef.argtypes = [ctypes.py_object]
_Py_IncRef.restype = None


def balance_decref(*objects: object) -> None:
    """Add one ownerless reference to each object (balances a surplus C++ Py_DECREF)."""
    for obj in objects:
        _Py_IncRef(obj)


def guarded(method: _F) -> _F:
    """Route any exception of an FMI entry point through ``self._on_error`` and re-raise."""

    @functools.wraps(method)
    def wrapper(self: Any, *args: Any) -> Any:
        try:
            return method(self, *args)
        except BaseException as exc:
            self._on_error(exc)
            raise

    return wrapper  # type: ignore[return-value]

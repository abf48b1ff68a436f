"""Lazy re-exports of a package's public names (private; PEP 562).

A package's ``__init__`` lists where each public name lives and gets a module
``__getattr__`` that imports that module on first use, so ``import controller.kinds`` (or
the command line's ``--help``) does not load numba, scipy and every law.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["lazy_getattr"]


def lazy_getattr(package: str, namespace: dict[str, Any],
                 where: Mapping[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` for ``package`` that imports ``where[name]`` (a module
    path) on first access of ``name`` and caches the value in ``namespace``."""
    def __getattr__(name: str) -> Any:
        try:
            module = where[name]
        except KeyError:
            raise AttributeError(f"module {package!r} has no attribute {name!r}") from None
        value = getattr(importlib.import_module(module), name)
        namespace[name] = value
        return value
    return __getattr__

"""Extension points of a scenario: extra TOML sections, components and post-processing.

An extension is registered once (at import of its module) with :func:`register_extension`;
the modules named in :data:`EXTENSION_MODULES` are imported when a scenario is loaded (add a
module there with a one-line edit, like ``COMMAND_MODULES`` of the CLI). Hooks, in the order
the extensions were registered:

``parse(table, where) -> config``
    Validates the extension's own TOML section (``where`` is its name; raise
    :class:`~confcheck.ConfigError`). Called also when the section is absent (with
    ``{}``), so defaults apply. The result is in ``scenario.extras[section]``.
``build(ctx: BuildContext) -> None``
    Adds components and rewires connections in ``ctx.system`` (a
    :class:`~.system.SystemBuilder`) after the standard system is assembled, e.g. a
    stabiliser between ``reference`` and ``controller``.
``summarize(ctx: PostContext) -> mapping``
    Extra or refined ``summary.json`` keys (merged over the standard ones).
``postprocess(ctx: PostContext) -> None``
    Writes figures or other files into ``ctx.out_dir`` after the results are written (only
    when ``[output] figures`` is true); ``ctx.scenario.output.animate`` is true for
    ``exocosim run --animate`` (no built-in hook draws an animation).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "EXTENSION_MODULES",
    "BuildContext",
    "Extension",
    "PostContext",
    "extensions",
    "register_extension",
]

EXTENSION_MODULES: tuple[str, ...] = (
    "orchestrator.exo.scenario.figures",
    "orchestrator.exo.walking.extension",
    # the walking stabiliser, comparison figures … add their modules here
)


@dataclass(frozen=True, kw_only=True)
class BuildContext:
    """What a ``build`` hook gets.

    Attributes
    ----------
    scenario : Scenario
    system : SystemBuilder
        Components, connections, start values, stop signals, record patterns (mutable).
    plan : GaitPlan or None
        The planned gait (``None`` for a CSV reference).
    params : ExoParams or None
        The nominal model (``None`` for a foreign plant).
    reference : tuple of 4 ndarrays
        ``(t, q, dq, ddq)`` on the master grid [s, rad, rad/s, rad/s²], shapes (N+1,),
        (N+1, n).
    """

    scenario: Any
    system: Any
    plan: Any
    params: Any
    reference: tuple[Any, Any, Any, Any]


@dataclass(kw_only=True)
class PostContext:
    """What ``summarize`` and ``postprocess`` hooks get.

    Attributes
    ----------
    scenario : Scenario
    records : numpy structured array
        The recorded results (``time`` + ``comp.var`` fields).
    summary : dict
        The summary so far (``summarize`` results are merged in after the call).
    out_dir : pathlib.Path or None
        Output directory (``None`` in ``summarize`` when nothing is written).
    plan, params
        As in :class:`BuildContext`.
    """

    scenario: Any
    records: Any
    summary: dict[str, Any]
    out_dir: Path | None
    plan: Any
    params: Any


@dataclass(frozen=True, kw_only=True)
class Extension:
    """A named extension; every hook is optional (see the module docstring)."""

    name: str
    parse: Callable[[Mapping[str, Any], str], Any] | None = None
    build: Callable[[BuildContext], None] | None = None
    summarize: Callable[[PostContext], Mapping[str, Any]] | None = None
    postprocess: Callable[[PostContext], None] | None = None
    section: bool = True
    """Whether ``name`` is also a TOML section the extension owns."""


_REGISTRY: dict[str, Extension] = {}


def register_extension(ext: Extension) -> Extension:
    """Register (or replace, by name) an extension; returns it."""
    _REGISTRY[ext.name] = ext
    return ext


def extensions(*, sections_only: bool = False) -> dict[str, Extension]:
    """Import :data:`EXTENSION_MODULES` and return the registered extensions by name."""
    for mod in EXTENSION_MODULES:
        importlib.import_module(mod)
    return {n: e for n, e in _REGISTRY.items() if e.section or not sections_only}

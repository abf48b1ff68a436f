"""The sweep spec (TOML): a base scenario, fixed overrides, a grid and Monte-Carlo draws.

Example
-------
.. code-block:: toml

    base = "scenario.toml"                 # optional; the default scenario otherwise
    [set]                                  # fixed overrides for every run
    "gait.steps" = 4
    [grid]                                 # full factorial, in the order written
    "plant.parameters.payload_mass" = { start = 0.0, stop = 30.0, num = 4 }
    "controller.type" = ["pid", "tde-ipid", "tde-ipidesmc"]
    [random]                               # Monte-Carlo draws, combined with the grid
    count = 20
    seed = 1
    "disturbance.push_force" = { uniform = [0.0, 80.0] }
    [[cases]]                              # optional: a union of small grids ("axes")
    name = "payload"
    "plant.parameters.payload_mass" = [0.0, 10.0]
    [[cases]]
    name = "step"
    "master.step" = [0.002, 0.004]
    "plant.parameters.payload_mass" = [0.0, 20.0]

Keys of ``[set]``, ``[grid]`` and ``[random]`` are dotted paths into the scenario TOML,
written quoted (``"plant.parameters.payload_mass"``) or as nested tables. The grid is the
full factorial of its lists (``start/stop/num`` = ``numpy.linspace``, endpoints included),
the last key varying fastest. Draws combine with the grid by **common random numbers**:
draw ``j`` is the same at every grid point, so ``count`` draws × ``G`` grid points give
``G·count`` runs, and two controllers are compared on identical payloads and pushes.

``[[cases]]`` (an array of tables, each with a unique ``name``) makes the sweep a *union*
of small factorials instead of one big one: every case is the full factorial of its own
dotted paths (a scalar is a one-value list), crossed with ``[grid]`` and the draws, and the
runs of a case carry the varied value ``case = "<name>"``, so ``[plot]`` and the reports can
group by it. This is how an envelope varies each axis alone from the nominal point.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from confcheck import ConfigError, checks
from orchestrator.cosim.sweep.distributions import Distribution, parse_distribution
from orchestrator.cosim.sweep.paths import flatten_leaves, split_path

__all__ = ["CASE_PATH", "TOP_KEYS", "SweepSpec", "load_sweep_spec", "sweep_spec_from_mapping"]

TOP_KEYS: tuple[str, ...] = ("base", "results", "set", "grid", "random", "plot", "cases")
CASE_PATH = "case"
"""The varied value that names a run's ``[[cases]]`` entry (not a scenario key)."""
_RANGE_KEYS = {"start", "stop", "num"}
_RESULTS = ("summary", "all")
MAX_RUNS = 100_000
"""Largest number of runs a spec may ask for (grid points × draws), a guard against typos."""


def _is_range(value: Any) -> bool:
    return isinstance(value, Mapping) and set(value) == _RANGE_KEYS


def _is_grid_leaf(value: Any) -> bool:
    """A grid table of scalars only is a value (a range, checked later), not a sub-path."""
    return isinstance(value, Mapping) and bool(value) and all(
        not isinstance(v, (Mapping, list)) for v in value.values())


def _is_random_leaf(value: Any) -> bool:
    """A random table without sub-tables is a distribution, not a sub-path."""
    return isinstance(value, Mapping) and bool(value) and all(
        not isinstance(v, Mapping) for v in value.values())


def _grid_values(path: str, value: Any) -> tuple[Any, ...]:
    key = f"grid.{path}"
    if _is_range(value):
        start = checks.number(f"{key}.start", value["start"])
        stop = checks.number(f"{key}.stop", value["stop"])
        num = checks.integer(f"{key}.num", value["num"], lower=1, upper=MAX_RUNS)
        return tuple(float(x) for x in np.linspace(start, stop, num))
    if isinstance(value, Mapping):
        raise ConfigError(key, f"a grid is a list or {{ start, stop, num }}, got keys "
                               f"{checks.shown(sorted(value))}")
    if not isinstance(value, list):
        raise ConfigError(key, f"a grid is a list or {{ start, stop, num }}, got "
                               f"{checks.shown(value)}")
    if len(value) == 0:
        raise ConfigError(key, "empty grid (give at least one value)")
    return tuple(value)


@dataclass(frozen=True, kw_only=True)
class SweepSpec:
    """A validated sweep spec (see the module docstring).

    Parameters
    ----------
    base : pathlib.Path or None
        Base scenario TOML (``None`` = the built-in default scenario).
    fixed : mapping of str to value
        ``[set]``: dotted path → value applied to every run.
    grid : tuple of (str, tuple)
        ``[grid]``: dotted path → values, in file order (last varies fastest).
    random : tuple of Distribution
        ``[random]`` distributions.
    count : int
        Draws per grid point [-] (1 without ``[random]``: no draws).
    seed : int
        Seed of the draws [-].
    results : {"summary", "all"}
        What each run writes under ``runs/<id>/`` besides ``run.toml``: ``summary.json``
        only, or also ``results.csv`` and the figures.
    plot : mapping
        ``[plot]`` options: ``x`` (dotted path on the x axis), ``group`` (path whose values
        get one line each).
    cases : tuple of (str, tuple of (str, tuple))
        ``[[cases]]``: ``(name, grid)`` per case, ``grid`` like :attr:`grid`.
    source : pathlib.Path or None
        The spec file (named in errors).
    """

    base: Path | None = None
    fixed: Mapping[str, Any] = field(default_factory=lambda: MappingProxyType({}))
    grid: tuple[tuple[str, tuple[Any, ...]], ...] = ()
    random: tuple[Distribution, ...] = ()
    count: int = 1
    seed: int = 0
    results: str = "summary"
    plot: Mapping[str, str] = field(default_factory=lambda: MappingProxyType({}))
    source: Path | None = None
    cases: tuple[tuple[str, tuple[tuple[str, tuple[Any, ...]], ...]], ...] = ()

    @property
    def varied(self) -> tuple[str, ...]:
        """Dotted paths that change between runs (grid, then ``case`` and the cases' paths
        in first-seen order, then random)."""
        case_paths = list(dict.fromkeys(p for _, g in self.cases for p, _ in g))
        return (tuple(p for p, _ in self.grid) + ((CASE_PATH,) if self.cases else ())
                + tuple(case_paths) + tuple(d.path for d in self.random))

    @property
    def n_grid(self) -> int:
        """Number of grid points [-]: ``[grid]`` points × the cases' points (1 for none)."""
        n = int(np.prod([len(v) for _, v in self.grid], dtype=np.int64)) if self.grid else 1
        if self.cases:
            n *= sum(math.prod(len(v) for _, v in g) for _, g in self.cases)
        return n

    @property
    def n_runs(self) -> int:
        """Total number of runs [-]: grid points × draws."""
        return self.n_grid * self.count


def _check_path(source: object, section: str, path: str) -> None:
    try:
        split_path(path)
    except ValueError as exc:
        raise ConfigError(f"{section}.{path}", str(exc), source=source) from None


def sweep_spec_from_mapping(data: Mapping[str, Any], *, base_dir: Path = Path("."),
                            source: Path | None = None) -> SweepSpec:
    """Validate a parsed sweep spec (paths are checked against the scenario later, by
    :func:`orchestrator.exo.sweep.plan.plan_runs`).

    Raises
    ------
    ConfigError
        Unknown top-level key, a bad path, an empty grid, bad distribution bounds, a path
        both fixed and varied; the message starts with ``source``.
    """
    try:
        return _build(data, base_dir, source)
    except ConfigError as exc:
        raise exc.at(source) from None


def _build(data: Mapping[str, Any], base_dir: Path, source: Path | None) -> SweepSpec:
    checks.reject_unknown("", data, TOP_KEYS)
    base = None
    if "base" in data:
        base = checks.path("base", data["base"], base_dir)
        if not base.is_file():
            raise ConfigError("base", f"scenario file {str(base)!r} does not exist")
    results = checks.choice("results", data.get("results", "summary"), _RESULTS)
    for name in ("set", "grid", "random", "plot"):
        if name in data:
            checks.table(name, data[name])
    fixed = dict(flatten_leaves(data.get("set", {}), lambda v: False))
    for path in fixed:
        _check_path(source, "set", path)
    grid = []
    for path, value in flatten_leaves(data.get("grid", {}), _is_grid_leaf):
        _check_path(source, "grid", path)
        grid.append((path, _grid_values(path, value)))
    if "grid" in data and not grid:
        raise ConfigError("grid", "empty grid table (give at least one varied quantity)")
    rnd = dict(data.get("random", {}))
    count, seed, dists = 1, 0, []
    if "random" in data:
        count = checks.integer("random.count", rnd.pop("count", None), lower=1, upper=MAX_RUNS)
        seed = checks.integer("random.seed", rnd.pop("seed", 0), lower=0)
        for path, value in flatten_leaves(rnd, _is_random_leaf):
            _check_path(source, "random", path)
            dists.append(parse_distribution(path, value))
        if not dists:
            raise ConfigError("random", "no quantity to draw (give e.g. "
                                        "\"disturbance.push_force\" = { uniform = [0, 80] })")
    cases = _cases(data.get("cases", []), source)
    case_paths = list(dict.fromkeys(p for _, g in cases for p, _ in g))
    varied = [p for p, _ in grid] + [d.path for d in dists]
    seen: set[str] = set()
    for path in varied + case_paths:
        if path in seen:
            raise ConfigError(path, "varied twice (in [grid], [[cases]] or [random])")
        if path in fixed:
            raise ConfigError(f"set.{path}", "both fixed in [set] and varied")
        seen.add(path)
    varied = [p for p, _ in grid] + ([CASE_PATH] if cases else []) + case_paths + \
        [d.path for d in dists]
    plot = dict(data.get("plot", {}))
    checks.reject_unknown("plot", plot, ("x", "group"))
    for k, v in plot.items():
        if v not in varied:
            raise ConfigError(f"plot.{k}", f"{checks.shown(v)} is not a varied quantity "
                                           f"(varied: {', '.join(varied) or 'none'})")
    n_runs = math.prod(len(v) for _, v in grid) * count
    if cases:
        n_runs *= sum(math.prod(len(v) for _, v in g) for _, g in cases)
    if n_runs > MAX_RUNS:
        raise ConfigError("grid", f"{n_runs} runs asked for, more than {MAX_RUNS}")
    return SweepSpec(base=base, fixed=MappingProxyType(fixed), grid=tuple(grid),
                     random=tuple(dists), count=count, seed=seed, results=results,
                     plot=MappingProxyType(plot), source=source, cases=cases)


def _cases(value: Any, source: Path | None
           ) -> tuple[tuple[str, tuple[tuple[str, tuple[Any, ...]], ...]], ...]:
    """Validate ``[[cases]]``: a list of tables, each a unique ``name`` and dotted paths."""
    if not isinstance(value, list) or not all(isinstance(c, Mapping) for c in value):
        raise ConfigError("cases", "must be an array of tables ([[cases]]), got "
                                   f"{value!r}")
    out, names = [], set()
    for i, case in enumerate(value, start=1):
        where = f"cases[{i}]"
        name = case.get("name")
        if not isinstance(name, str) or not name.strip():
            raise ConfigError(f"{where}.name", f"must be a non-empty string, got {name!r}")
        if name in names:
            raise ConfigError(f"{where}.name", f"{name!r} is used twice")
        names.add(name)
        rest = {k: v for k, v in case.items() if k != "name"}
        grid = []
        for path, v in flatten_leaves(rest, _is_grid_leaf):
            _check_path(source, where, path)
            if path == CASE_PATH:
                raise ConfigError(f"{where}.{path}", "is reserved for the case name")
            values = v if isinstance(v, list) or _is_range(v) else [v]
            grid.append((path, _grid_values(path, values)))
        if not grid:
            raise ConfigError(where, "a case varies nothing (give at least one dotted path)")
        out.append((name, tuple(grid)))
    return tuple(out)


def load_sweep_spec(path: str | Path) -> SweepSpec:
    """Read and validate a sweep spec TOML file (relative ``base`` = next to the spec).

    Raises
    ------
    FileNotFoundError
        The spec file does not exist.
    ConfigError
        Malformed TOML or an invalid spec (the message starts with the file).
    """
    source = Path(path)
    data = checks.read_toml(source, "spec", "sweep spec")
    return sweep_spec_from_mapping(data, base_dir=source.parent, source=source)



"""Expand a sweep spec into runs and validate every run's scenario before any run starts.

Run order is grid-major: run ``index = g·count + j`` is grid point ``g`` (last grid key
fastest) with draw ``j``. A run's id is ``r`` + the first 10 hex digits of the SHA-1 of its
varied values (canonical JSON), so ids are stable when the spec is edited or re-run and
``--resume`` can match results to runs.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from confcheck import ConfigError
from orchestrator.cosim.sweep.distributions import draw_column
from orchestrator.cosim.sweep.paths import get_path, set_path
from orchestrator.cosim.sweep.spec import CASE_PATH, SweepSpec
from orchestrator.exo.scenario import scenario_from_mapping
from orchestrator.exo.scenario.build import ensure_exo_fmu
from orchestrator.exo.scenario.sections import COMMON_TUNING

__all__ = [
    "NOISE_SEED_PATH",
    "PATH_KEYS",
    "RunTask",
    "base_document",
    "plan_runs",
    "run_id_of",
    "validate_runs",
]

NOISE_SEED_PATH = "disturbance.seed"
"""With ``[random]`` draws, draw ``j`` also gets its own measurement-noise seed here (unless
the spec sets or varies it), the same at every grid point (common random numbers)."""

PATH_KEYS: tuple[str, ...] = ("plant.fmu", "reference.csv", "controller.tuning")
"""Scenario keys holding file names, made absolute so a run's scenario works anywhere."""


@dataclass(frozen=True, kw_only=True)
class RunTask:
    """One run of a sweep: everything a worker needs (plain, picklable data).

    Attributes
    ----------
    run_id : str
        Stable id ``r<10 hex>`` from the varied values.
    index, grid_index, draw : int
        Position in the sweep, grid point and Monte-Carlo draw (0 without ``[random]``).
    seed : int or None
        The spec's ``[random] seed`` (``None`` without draws).
    values : tuple of (str, value)
        The varied values by dotted path (spec order).
    document : dict
        The run's whole scenario TOML document (base + ``[set]`` + values), paths absolute.
    base_dir : str
        Directory that relative paths of the document are resolved against.
    results : {"summary", "all"}
        What the run writes.
    """
    run_id: str
    index: int
    grid_index: int
    draw: int
    seed: int | None
    values: tuple[tuple[str, Any], ...]
    document: dict[str, Any]
    base_dir: str = "."
    results: str = "summary"

    @property
    def values_dict(self) -> dict[str, Any]:
        """The varied values as a dict (dotted path → value)."""
        return dict(self.values)


def run_id_of(values: Sequence[tuple[str, Any]]) -> str:
    """The stable id of a run with these varied values."""
    text = json.dumps(sorted((p, v) for p, v in values), separators=(",", ":"))
    return "r" + hashlib.sha1(text.encode("utf-8")).hexdigest()[:10]


def base_document(spec: SweepSpec) -> dict[str, Any]:
    """The base scenario as a TOML document (``{}`` = defaults) with absolute file paths.

    Raises
    ------
    ConfigError
        The base scenario is malformed TOML.
    """
    if spec.base is None:
        return {}
    try:
        doc = tomllib.loads(spec.base.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("base", f"{spec.base}: malformed TOML: {exc}", source=spec.source) from None
    for key in PATH_KEYS:
        value = get_path(doc, key)
        if isinstance(value, str) and value != COMMON_TUNING:  # a name, not a path
            p = Path(value).expanduser()
            set_path(doc, key, str(p if p.is_absolute() else (spec.base.parent / p).resolve()))
    return doc


def plan_runs(spec: SweepSpec) -> list[RunTask]:
    """All runs of ``spec``, in sweep order (grid-major, then cases in file order, draws
    fastest).

    Raises
    ------
    ConfigError
        A path cannot be set in the document (it crosses a value).
    """
    base = base_document(spec)
    base_dir = str((spec.base.parent if spec.base is not None else Path(".")).resolve())
    for path, value in spec.fixed.items():
        _set(spec, base, f"set.{path}", path, value)
    grid_points = [list(zip([p for p, _ in spec.grid], point)) for point in
                   itertools.product(*[v for _, v in spec.grid])] if spec.grid else [[]]
    if spec.cases:
        grid_points = [point + [(CASE_PATH, name)] + list(zip([p for p, _ in grid], cpoint))
                       for point in grid_points for name, grid in spec.cases
                       for cpoint in itertools.product(*[v for _, v in grid])]
    columns = {d.path: draw_column(d, spec.seed, spec.count) for d in spec.random}
    noise = bool(spec.random) and NOISE_SEED_PATH not in spec.fixed \
        and NOISE_SEED_PATH not in spec.varied
    tasks = []
    for g, point in enumerate(grid_points):
        for j in range(spec.count):
            values = list(point)
            values += [(d.path, columns[d.path][j]) for d in spec.random]
            if noise:
                ss = np.random.SeedSequence([spec.seed, j])
                values.append((NOISE_SEED_PATH, int(ss.generate_state(1)[0])))
            doc = copy.deepcopy(base)
            for path, value in values:
                if path != CASE_PATH:
                    _set(spec, doc, path, path, value)
            tasks.append(RunTask(run_id=run_id_of(values), index=len(tasks), grid_index=g,
                                 draw=j, seed=spec.seed if spec.random else None,
                                 values=tuple(values), document=doc, base_dir=base_dir,
                                 results=spec.results))
    return tasks


def _set(spec: SweepSpec, doc: dict[str, Any], key: str, path: str, value: Any) -> None:
    if path in PATH_KEYS and isinstance(value, str) and value != COMMON_TUNING \
            and not Path(value).is_absolute():
        here = spec.source.parent if spec.source is not None else Path(".")
        value = str((here / Path(value).expanduser()).resolve())
    try:
        set_path(doc, path, copy.deepcopy(value))
    except ValueError as exc:
        raise ConfigError(key, str(exc), source=spec.source) from None


def validate_runs(spec: SweepSpec, tasks: Sequence[RunTask]) -> None:
    """Build every run's :class:`~orchestrator.exo.scenario.Scenario` and check its FMU
    parameter names against the FMU's model description, before anything runs.

    The first problem found raises, naming the spec file, the run and the dotted key.

    Raises
    ------
    ConfigError
        An unknown section, key or FMU parameter, or a bad value, in some run.
    OSError
        A file the scenarios need is missing.
    """
    checked: dict[Path, Mapping[str, str]] = {}
    for task in tasks:
        where = f"run {task.run_id} ({_describe(task.values)})"
        try:
            scenario = scenario_from_mapping(task.document, base_dir=Path(task.base_dir))
        except ConfigError as exc:
            raise ConfigError(exc.key, f"{where}: {exc.message}", source=spec.source) from None
        fmu = _fmu_of(scenario)
        if fmu not in checked:
            checked[fmu] = _settable_variables(fmu)
        names = checked[fmu]
        for name in scenario.plant.parameters:
            if name not in names:
                raise ConfigError(f"plant.parameters.{name}",
                                  f"{where}: {fmu.name} has no parameter or input {name!r}",
                                  source=spec.source)


def _describe(values: Sequence[tuple[str, Any]]) -> str:
    return ", ".join(f"{p}={v!r}" for p, v in values) or "base scenario"


def _fmu_of(scenario: Any) -> Path:
    return Path(scenario.plant.fmu) if scenario.plant.fmu is not None else ensure_exo_fmu()


def _settable_variables(fmu: Path) -> Mapping[str, str]:
    """Names of the FMU's parameters and inputs → causality (read with fmpy)."""
    from fmpy import read_model_description
    if not fmu.is_file():
        raise FileNotFoundError(f"plant FMU {str(fmu)!r} does not exist")
    try:
        md = read_model_description(str(fmu))
    # fmpy raises bare exceptions for bad archives
    except Exception as exc:  # noqa: BLE001
        raise OSError(f"{fmu}: not a readable FMU ({exc})") from None
    return {v.name: v.causality for v in md.modelVariables
            if v.causality in ("parameter", "input")}

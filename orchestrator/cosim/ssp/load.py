"""Load an SSP 1.0 archive into the master: check everything, then build and run.

:func:`load_ssp` (1) extracts the archive with the FMU archive checks
(:func:`~orchestrator.cosim.fmu_archive.extract_archive`: zip-slip, bombs, links);
(2) reads the system (:func:`~.ssd.parse_ssd`); (3) checks that every component's FMU is in
the archive, (4) loads each FMU (:class:`~orchestrator.cosim.fmu_component.FMUComponent`:
FMI 2.0 or 3.0 Co-Simulation), (5) checks every connection's connectors against the SSD and
the FMUs' variables and causalities, every bound parameter against the FMU, and
(6) that no connection cycle runs through outputs with direct feedthrough. All problems of a
stage are reported together in one :class:`~.errors.SSPError` before any FMU is
instantiated or stepped. Components are stepped in the SSD's element order (Gauss-Seidel:
a component sees the outputs of the components before it at the end of their step).
"""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from confcheck import ConfigError
from orchestrator.cosim.fmu_archive import (
    DEFAULT_LIMITS,
    ArchiveLimits,
    FMUArchiveError,
    extract_archive,
)
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.interrupt import StopRequest
from orchestrator.cosim.master import Master, MasterConfig, RunResult
from orchestrator.cosim.ssp.errors import SSPError
from orchestrator.cosim.ssp.loops import find_cycle
from orchestrator.cosim.ssp.ssd import ParameterValue, SspDescription, parse_ssd

__all__ = ["SspSystem", "load_ssp", "run_ssp"]


@dataclass
class SspSystem:
    """A checked SSP system, its FMUs loaded (not instantiated).

    Attributes
    ----------
    path : pathlib.Path
        The archive.
    description : SspDescription
    components : list of FMUComponent
        In the SSD's element order.
    connections : list of (str, str)
        ``("comp.output", "comp.input")``.
    start_values : dict
        Bound parameter values by component and variable.
    """

    path: Path
    description: SspDescription
    components: list[FMUComponent]
    connections: list[tuple[str, str]]
    start_values: dict[str, dict[str, ParameterValue]]
    _dir: str

    def master_config(self, *, step: float | None = None, stop_time: float | None = None,
                      algorithm: str = "gauss-seidel", record_every: int = 1) -> MasterConfig:
        """The run's grid: the arguments, else the DefaultExperiment, else the FMUs'.

        Raises
        ------
        SSPError
            No step size or stop time anywhere.
        """
        d = self.description
        fmu_steps, fmu_stops = [], []
        for c in self.components:
            de = c.model_description.defaultExperiment
            if de is not None and de.stepSize not in (None, ""):
                fmu_steps.append(float(de.stepSize))
            if de is not None and de.stopTime not in (None, ""):
                fmu_stops.append(float(de.stopTime))
        h = step if step is not None else d.step if d.step is not None else (
            min(fmu_steps) if fmu_steps else None)
        stop = stop_time if stop_time is not None else d.stop_time if d.stop_time is not None \
            else (min(fmu_stops) if fmu_stops else None)
        if h is None:
            raise SSPError(self.path, [("no communication step size (no FixedStepAlgorithm "
                                        "annotation, no FMU default); give one")])
        if stop is None:
            raise SSPError(self.path, [("no stop time (DefaultExperiment or FMU default); "
                                        "give one")])
        return MasterConfig(step=h, stop_time=stop, start_time=d.start_time,
                            algorithm=algorithm, record_every=record_every)

    def master(self, config: MasterConfig, *, record: Sequence[str] | None = None,
               stop_signals: Mapping[str, str] | None = None) -> Master:
        """The master over this system (all outputs recorded unless ``record`` is given)."""
        return Master(self.components, self.connections, config=config,
                      start_values=self.start_values, record=record,
                      outputs=["*.*"] if record is None else [],
                      stop_signals=stop_signals)

    def free(self) -> None:
        """Free the FMUs and remove the extracted archive (safe to call twice)."""
        for c in self.components:
            c.free()
        shutil.rmtree(self._dir, ignore_errors=True)


def _check_connections(d: SspDescription, comps: Mapping[str, FMUComponent]) -> list[str]:
    problems: list[str] = []
    declared = {c.name: c.connectors for c in d.components}
    for c in d.components:
        fmu = comps[c.name]
        for conn, kind in c.connectors.items():
            var = fmu.variables.get(conn)
            if var is None:
                problems.append(f"component {c.name!r}: connector {conn!r} is not a variable "
                                "of its FMU")
            elif kind in ("input", "output") and var.causality != kind:
                problems.append(f"component {c.name!r}: connector {conn!r} is declared "
                                f"{kind} but is a {var.causality} of its FMU")
        for p in c.parameters:
            if p not in fmu.variables:
                problems.append(f"component {c.name!r}: bound parameter {p!r} is not a "
                                "variable of its FMU")
    for k in d.connections:
        text = f"{k.start_element}.{k.start_connector} -> {k.end_element}.{k.end_connector}"
        for elem, conn, want in ((k.start_element, k.start_connector, "output"),
                                 (k.end_element, k.end_connector, "input")):
            if elem not in comps:
                problems.append(f"connection {text}: unknown component {elem!r}")
                continue
            if conn not in declared[elem]:
                problems.append(f"connection {text}: unknown connector {conn!r} of "
                                f"component {elem!r}")
                continue
            var = comps[elem].variables.get(conn)
            if var is not None and var.causality != want:
                problems.append(f"connection {text}: {elem}.{conn} is a {var.causality}, "
                                f"not an {want}")
    return problems


def load_ssp(path: str | os.PathLike[str], *,
             limits: ArchiveLimits = DEFAULT_LIMITS) -> SspSystem:
    """Check and load an SSP archive (see the module docstring); free it when done.

    Raises
    ------
    FMUArchiveError
        The archive itself is unsafe or not a zip archive.
    SSPError
        Anything else that stops it from running (all problems of the stage at once).
    ComponentError
        An FMU's shared library cannot be loaded.
    """
    path = Path(path)
    tmp = tempfile.mkdtemp(prefix="exocosim-ssp-")
    comps: dict[str, FMUComponent] = {}
    try:
        extract_archive(path, Path(tmp), limits=limits)
        d = parse_ssd(Path(tmp))
        if d.problems:
            raise SSPError(path, d.problems)
        if not d.components:
            raise SSPError(path, ["the system has no components"])
        problems = []
        names = [c.name for c in d.components]
        for c in d.components:
            if not c.name or "." in c.name or names.count(c.name) > 1:
                problems.append(f"component name {c.name!r} must be unique, non-empty, "
                                "without dots")
            src = c.source.removeprefix("./")
            f = Path(tmp, src)
            if "://" in src or src.startswith("/") or ".." in Path(src).parts:
                problems.append(f"component {c.name!r}: source {c.source!r} is not a path "
                                "inside the archive")
            elif not f.is_file():
                problems.append(f"component {c.name!r}: resource {c.source!r} is missing "
                                "from the archive")
        if problems:
            raise SSPError(path, problems)
        for c in d.components:
            src = c.source.removeprefix("./")
            try:
                comps[c.name] = FMUComponent(c.name, Path(tmp, src))
            except FMUArchiveError as exc:
                problems.append(f"component {c.name!r} ({c.source}): {exc.problem}")
        if problems:
            raise SSPError(path, problems)
        problems = _check_connections(d, comps)
        if problems:
            raise SSPError(path, problems)
        conns = [(f"{k.start_element}.{k.start_connector}",
                  f"{k.end_element}.{k.end_connector}") for k in d.connections]
        cycle = find_cycle({n: c.model_description for n, c in comps.items()}, conns)
        if cycle is not None:
            raise SSPError(path, ["algebraic loop through outputs with direct feedthrough: "
                                  + " -> ".join(cycle)])
        return SspSystem(path=path, description=d, components=[comps[n] for n in names],
                         connections=conns,
                         start_values={c.name: dict(c.parameters) for c in d.components},
                         _dir=tmp)
    except BaseException:
        for c in comps.values():
            c.free()
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def run_ssp(path: str | os.PathLike[str], *, step: float | None = None,
            stop_time: float | None = None, algorithm: str = "gauss-seidel",
            record: Sequence[str] | None = None, record_every: int = 1,
            stop_signals: Mapping[str, str] | None = None,
            stop_request: StopRequest | None = None) -> RunResult:
    """Load, run and free an SSP system; returns the master's result (see :func:`load_ssp`).

    Raises
    ------
    FMUArchiveError, SSPError, ComponentError, ConnectionCheckError, ConfigError
        Before any step (the run's own failures are in the result's ``status``).
    """
    if step is not None and not step > 0:
        raise ConfigError("step", f"must be > 0 s, got {step!r}")
    system = load_ssp(path)
    try:
        config = system.master_config(step=step, stop_time=stop_time, algorithm=algorithm,
                                      record_every=record_every)
        master = system.master(config, record=record, stop_signals=stop_signals)
    except BaseException:
        system.free()
        raise
    try:
        return master.run(stop_request=stop_request)
    finally:
        shutil.rmtree(system._dir, ignore_errors=True)

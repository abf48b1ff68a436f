"""Open an FMU in process or isolated in a child process, by an explicit choice or by trust.

The default policy: an FMU runs isolated (:class:`~.isolated.IsolatedFMUComponent`) unless
its ``modelIdentifier`` (read from ``modelDescription.xml`` after the archive checks, never
from the file name) is one the caller trusts; trusted FMUs load in this process
(:class:`~.fmu_component.FMUComponent`), which is faster.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from pathlib import Path

from orchestrator.cosim.fmu_archive import check_fmu
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.isolated import ChildLimits, IsolatedFMUComponent

__all__ = ["model_identifier", "open_fmu"]


def model_identifier(path: str | os.PathLike[str]) -> str:
    """The Co-Simulation ``modelIdentifier`` of an FMU, after the archive checks that come
    before extraction (:func:`~orchestrator.cosim.fmu_archive.check_fmu`; nothing is
    written: loading the FMU extracts it with the full checks).

    Raises
    ------
    orchestrator.cosim.fmu_archive.FMUArchiveError
        The archive is unsafe or not an FMI 2.0 or 3.0 Co-Simulation FMU for this platform.
    """
    return check_fmu(path)


def open_fmu(name: str, path: str | os.PathLike[str], *, isolate: bool | None = None,
             trusted: Collection[str] = (), limits: ChildLimits | None = None,
             step_timeout: float = 60.0) -> FMUComponent | IsolatedFMUComponent:
    """Load an FMU as a master component, isolated or not.

    Parameters
    ----------
    name : str
        Instance name.
    path : str or os.PathLike
        The ``.fmu`` archive.
    isolate : bool or None
        ``True``/``False`` decide; ``None`` isolates unless the FMU's modelIdentifier is in
        ``trusted``.
    trusted : collection of str
        Model identifiers that run in process by default.
    limits : ChildLimits, optional
        Memory and CPU-time limits of the child (isolated only; default none).
    step_timeout : float
        Longest FMI call [s] before the child is killed (isolated only; 0 = none).

    Raises
    ------
    orchestrator.cosim.fmu_archive.FMUArchiveError, ComponentError
        As the two component classes.
    """
    if isolate is None:  # a missing file: FMUComponent names it
        isolate = Path(path).is_file() and model_identifier(path) not in set(trusted)
    if isolate:
        return IsolatedFMUComponent(name, path, limits=limits, step_timeout=step_timeout)
    return FMUComponent(name, path)

"""Exceptions of the sweep package; each carries the data that locates the problem.

Spec problems raise :class:`confcheck.ConfigError` (``ValueError``) whose key is the
dotted path in the sweep spec (``grid.plant.parameters.payload_mass`` …) and whose ``source``
is the spec file, so the CLI prints one line before any run starts.
"""

from __future__ import annotations

from confcheck import ConfigError

__all__ = ["ConfigError", "SchedulerUnreachableError"]


class SchedulerUnreachableError(OSError):
    """No Dask scheduler answered at ``address`` within ``timeout`` seconds.

    Attributes
    ----------
    address : str
        The scheduler address given (``tcp://host:8786`` …).
    timeout : float
        Connect timeout used [s].
    reason : str
        What the connection attempt reported.
    """

    def __init__(self, address: str, timeout: float, reason: str) -> None:
        self.address = address
        self.timeout = timeout
        self.reason = reason
        super().__init__(f"cannot connect to the Dask scheduler at {address!r} within "
                         f"{timeout:g} s ({reason})")

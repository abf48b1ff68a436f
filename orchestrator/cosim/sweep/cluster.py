"""The Dask client of a sweep: an embedded ``LocalCluster`` or an existing scheduler.

Every run is one task in a worker *process* (``processes=True``, one thread per worker, so
each run has its own FMU instance and interpreter). A worker that dies mid-run is not
retried by Dask: the scheduler's ``distributed.scheduler.allowed-failures`` is set to 0
for the embedded cluster, so the task fails at once with ``KilledWorker`` and the sweep
decides (it runs it again with its FMU isolated, up to ``--retries`` times:
:mod:`orchestrator.exo.sweep.execute`). An external scheduler uses its own setting: with
Dask's default (3) it reruns a task whose worker died up to 3 times itself, in process,
before the sweep sees ``KilledWorker``; start it with
``DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES=0`` for the sweep's behaviour.
"""

from __future__ import annotations

import contextlib
import logging
import os
from collections.abc import Iterator
from typing import Any

from orchestrator.cosim.sweep.errors import SchedulerUnreachableError

__all__ = ["DASK_CONFIG", "DEFAULT_RETRIES", "dask_client", "default_workers",
           "total_threads", "worker_died"]

DEFAULT_RETRIES = 2
"""Tries after the first for a run whose worker process died (``--retries``)."""

DASK_CONFIG: dict[str, Any] = {
    "distributed.scheduler.allowed-failures": 0,
    "distributed.scheduler.worker-saturation": 1.0,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.system-monitor.gil.enabled": False,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
}
"""Dask settings of the embedded cluster: no retry of a task whose worker died; no
statistical profiler (it samples the run's Python stack every 10 ms and took ~20 % of a
run's CPU time here) and no GIL-contention monitor in the workers; glibc's own heap
trimming in the workers (Dask's ``MALLOC_TRIM_THRESHOLD_=65536`` fixes glibc's mmap
threshold, so every array above 128 KiB is mapped and page-faulted afresh: a walk's summary
took 2–3× its CPU time in a worker)."""


def worker_died(exc: BaseException) -> bool:
    """True when ``exc`` is Dask's report that a task's worker process died
    (``distributed.KilledWorker``), as opposed to an error raised by the task."""
    from distributed import KilledWorker
    return isinstance(exc, KilledWorker)


def default_workers() -> int:
    """The number of usable cores [-] (the default ``--workers``)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover (not Linux)
        return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def dask_client(*, workers: int | None = None, scheduler: str | None = None,
                connect_timeout: float = 5.0) -> Iterator[Any]:
    """A ``distributed.Client`` for the sweep, closed (and the local cluster stopped) after.

    Parameters
    ----------
    workers : int, optional
        Worker processes of the embedded ``LocalCluster`` [-] (default: the core count);
        ignored with ``scheduler``.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``).
    connect_timeout : float
        How long to try to reach ``scheduler`` [s].

    Raises
    ------
    SchedulerUnreachableError
        ``scheduler`` did not answer within ``connect_timeout``.
    ValueError
        ``workers`` < 1.
    """
    import dask
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            client = Client(scheduler, timeout=f"{connect_timeout}s")
        # OSError, TimeoutError, ValueError for a bad address
        except Exception as exc:  # noqa: BLE001
            reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            raise SchedulerUnreachableError(scheduler, connect_timeout, reason) from None
        try:
            yield client
        finally:
            client.close()
        return
    n = default_workers() if workers is None else int(workers)
    if n < 1:
        raise ValueError(f"--workers must be >= 1, got {n}")
    with dask.config.set(DASK_CONFIG):
        # no dashboard; the scheduler's small HTTP server (health routes) on a free port
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL,
                               scheduler_kwargs={"dashboard_address": ":0"})
        try:
            client = Client(cluster)
            try:
                yield client
            finally:
                client.close()
        finally:
            cluster.close()


def total_threads(client: Any) -> int:
    """Worker threads currently connected to ``client``'s scheduler [-] (at least 1)."""
    try:
        return max(1, sum(client.nthreads().values()))
    # scheduler busy removing a dead worker: keep going with one slot
    except Exception:  # noqa: BLE001
        return 1

"""A map-like callable over a Dask client, for ``scipy.optimize.differential_evolution``'s
``workers`` argument (scipy calls ``workers(func, iterable)`` once per generation)."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from typing import Any

from orchestrator.cosim.sweep.cluster import DEFAULT_RETRIES, total_threads, worker_died

__all__ = ["DaskMap"]


def _apply_chunk(func: Callable[[Any], Any], chunk: list[Any]) -> list[Any]:
    return [func(x) for x in chunk]


class DaskMap:
    """``DaskMap(client)(func, xs) == list(map(func, xs))``, evaluated on the Dask workers.

    The function is scattered to the workers once (and again only when a different
    function object is passed); the items are split into as many chunks as the cluster
    has worker threads (``chunked=True``, for cheap evaluations like the planned-ZMP cost)
    or sent one per task (``chunked=False``, for co-simulations of seconds each).

    A chunk whose worker process died (``KilledWorker``) is submitted again, up to
    ``retries`` times; after that, or on any other error, the error is raised.

    Parameters
    ----------
    client : distributed.Client
    chunked : bool
        Group items into one task per worker thread.
    retries : int
        Tries after the first for a chunk whose worker died (>= 0).
    """

    def __init__(self, client: Any, *, chunked: bool = True,
                 retries: int = DEFAULT_RETRIES) -> None:
        if int(retries) < 0:
            raise ValueError(f"retries must be >= 0, got {retries}")
        self.client = client
        self.chunked = chunked
        self.retries = int(retries)
        self.resubmitted = 0  # chunks run again after their worker died
        self.calls = 0
        self._func: Any = None
        self._future: Any = None

    def _scattered(self, func: Callable[[Any], Any]) -> Any:
        if func is not self._func:
            self._future = self.client.scatter(func, broadcast=True, hash=False)
            self._func = func
        return self._future

    def __call__(self, func: Callable[[Any], Any], iterable: Iterable[Any]) -> list[Any]:
        """The list of ``func(x)`` for ``x`` in ``iterable``, in order."""
        items = list(iterable)
        if not items:
            return []
        self.calls += 1
        f = self._scattered(func)
        n = len(items) if not self.chunked else min(len(items), total_threads(self.client))
        bounds = [round(i * len(items) / n) for i in range(n + 1)]
        chunks = [items[a:b] for a, b in itertools.pairwise(bounds)]
        from distributed import as_completed

        futures = self.client.map(_apply_chunk, [f] * len(chunks), chunks, pure=False)
        which = {fut.key: i for i, fut in enumerate(futures)}
        tries = [1] * len(chunks)
        parts: list[list[Any]] = [[] for _ in chunks]
        done = as_completed(futures)
        for fut in done:
            i = which.pop(fut.key)
            try:
                parts[i] = fut.result()
            except Exception as exc:
                if not worker_died(exc) or tries[i] > self.retries:
                    raise
                tries[i] += 1
                self.resubmitted += 1
                again = self.client.submit(_apply_chunk, f, chunks[i], pure=False)
                which[again.key] = i
                done.add(again)
        return [y for part in parts for y in part]

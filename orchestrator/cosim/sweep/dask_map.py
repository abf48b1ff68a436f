"""A map-like callable over a Dask client, for ``scipy.optimize.differential_evolution``'s
``workers`` argument (scipy calls ``workers(func, iterable)`` once per generation)."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Iterable
from typing import Any

from orchestrator.cosim.sweep.cluster import total_threads

__all__ = ["DaskMap"]


def _apply_chunk(func: Callable[[Any], Any], chunk: list[Any]) -> list[Any]:
    return [func(x) for x in chunk]


class DaskMap:
    """``DaskMap(client)(func, xs) == list(map(func, xs))``, evaluated on the Dask workers.

    The function is scattered to the workers once (and again only when a different
    function object is passed); the items are split into as many chunks as the cluster
    has worker threads (``chunked=True``, for cheap evaluations like the planned-ZMP cost)
    or sent one per task (``chunked=False``, for co-simulations of seconds each).

    Parameters
    ----------
    client : distributed.Client
    chunked : bool
        Group items into one task per worker thread.
    """

    def __init__(self, client: Any, *, chunked: bool = True) -> None:
        self.client = client
        self.chunked = chunked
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
        futures = self.client.map(_apply_chunk, [f] * len(chunks), chunks, pure=False)
        out: list[Any] = []
        for part in self.client.gather(futures):
            out.extend(part)
        return out

"""Named fields packed into one float64 vector, laid out from one declaration (private).

The compiled kernels take few arguments (each costs ~0.1 µs of dispatch), so a kernel's
state, constants and per-sample table are each one array. A :class:`Layout` declares the
fields of such an array once, in order, with their shapes; the offsets follow from it, and
the Python side reads and writes the fields as views (:meth:`Layout.view`), never through
literal offsets.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["Layout"]


class Layout:
    """Fields ``(name, shape)`` packed one after the other along an array's last axis.

    Parameters
    ----------
    *fields : (str, int or tuple of int)
        Name and shape of each field, in packing order (an int is a 1-D length; ``()``
        a scalar).

    Examples
    --------
    >>> L = Layout(("offset", (2, 2)), ("dt", ()))
    >>> L.starts(), L.width
    ((0, 4), 5)
    """

    def __init__(self, *fields: tuple[str, int | tuple[int, ...]]) -> None:
        self._fields: dict[str, tuple[int, tuple[int, ...]]] = {}
        self._slices: dict[str, tuple[slice, tuple[int, ...] | None]] = {}
        start = 0
        for name, shape in fields:
            if name in self._fields:
                raise ValueError(f"field {name!r} is declared twice")
            shp = (shape,) if isinstance(shape, int) else tuple(shape)
            self._fields[name] = (start, shp)
            size = math.prod(shp)
            # a 1-D field is a plain slice of a 1-D vector (no reshape: ~0.2 µs, not ~1 µs)
            self._slices[name] = (slice(start, start + size), None if len(shp) == 1 else shp)
            start += size
        self.width = start
        """Length of the packed axis (the sum of the fields' sizes)."""

    @property
    def names(self) -> tuple[str, ...]:
        """Field names in packing order."""
        return tuple(self._fields)

    def start(self, name: str) -> int:
        """Offset of the field ``name`` along the packed axis."""
        return self._fields[name][0]

    def starts(self) -> tuple[int, ...]:
        """Offsets of all fields, in packing order (for the kernels' module constants)."""
        return tuple(s for s, _ in self._fields.values())

    def view(self, packed: NDArray[np.float64], name: str) -> NDArray[np.float64]:
        """The field ``name`` of ``packed`` (..., width) as a view of shape
        ``(..., *shape)``; a scalar field of a 1-D ``packed`` is a 0-d view."""
        cut, shape = self._slices[name]
        if shape is None:
            return packed[..., cut]
        return packed[..., cut].reshape(packed.shape[:-1] + shape)

    def pack(self, packed: NDArray[np.float64], **values: object) -> None:
        """Write fields by name into ``packed`` (broadcast to each field's shape)."""
        for name, value in values.items():
            self.view(packed, name)[...] = value

"""The packed layouts of the stabiliser kernel: offsets generated from the declared tables."""

from __future__ import annotations

import numpy as np
import pytest

from controller._layout import Layout
from controller.stabilizer import _kernels as K

PREFIXES = {"TAB": ("T_",), "CONST": ("P_", "C_"), "ICONST": ("I_",), "STATE": ("S_",),
            "OUT": ("O_",)}


@pytest.mark.parametrize("table", list(PREFIXES))
def test_kernel_constants_are_the_declared_offsets(table):
    """Each module constant the kernels index with is the start of the field it names in
    its declared table (and every field has exactly one), so no offset is typed by hand."""
    layout: Layout = getattr(K, table)
    for name in layout.names:
        found = [p + name.upper() for p in PREFIXES[table] if hasattr(K, p + name.upper())]
        assert len(found) == 1, (table, name, found)
        assert getattr(K, found[0]) == layout.start(name), (table, name)


def test_layout_views_tile_the_vector_without_overlap():
    """The fields of a layout tile its vector exactly: writing each field's index into its
    view marks every entry once, in declaration order, and the width is the sum of sizes."""
    L = Layout(("a", (2, 2)), ("b", ()), ("c", 3))
    assert L.width == 8 and L.starts() == (0, 4, 5)
    v = np.full(L.width, -1.0)
    for i, name in enumerate(L.names):
        L.view(v, name)[...] = i
    assert v.tolist() == [0, 0, 0, 0, 1, 2, 2, 2]
    tab = np.zeros((5, L.width))
    L.pack(tab, c=np.arange(15.0).reshape(5, 3))
    assert np.array_equal(tab[:, 5:], np.arange(15.0).reshape(5, 3))
    with pytest.raises(ValueError, match="twice"):
        Layout(("a", 1), ("a", 2))

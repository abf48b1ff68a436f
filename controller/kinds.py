"""The names of the three control laws (no imports: the command line reads them for its
``--help`` without loading the laws)."""

from __future__ import annotations

__all__ = ["KINDS"]

KINDS: tuple[str, ...] = ("pid", "tde-ipid", "tde-ipidesmc")
"""Names accepted by :func:`controller.make_controller` (``controller.type`` in a scenario),
in the paper's order."""

"""Helpers of the tuning tests."""

from __future__ import annotations

from importlib import resources


def procedure_text() -> str:
    """The packaged ``controller/tuning.toml`` with its per-law gain tables cut out (its
    ``[exoskeleton.*]`` tables sit between ``[exoskeleton.pid]`` and ``[generic]``): the
    common procedure alone, as text, so a test can append tables of its own."""
    from controller.tuning import TUNING_FILE
    text = resources.files("controller").joinpath(TUNING_FILE).read_text("utf-8")
    return text[:text.index("[exoskeleton.pid]")] + text[text.index("[generic]"):]

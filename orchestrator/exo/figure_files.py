"""Headless matplotlib for the application's figures: the pyplot module on the Agg backend
and one way to write a figure to a file."""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["pyplot", "save_figure"]


def pyplot() -> Any:
    """``matplotlib.pyplot`` on the non-interactive Agg backend (imported on first use, so
    that runs without figures never load matplotlib)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save_figure(fig: Any, path: Path | str, dpi: int) -> Path:
    """Lay ``fig`` out tightly, write it to ``path`` at ``dpi`` [1/in], close it; returns
    ``path``.

    ``tight_layout`` leaves a placeholder layout engine on the figure, for which
    ``savefig`` draws the whole figure once more before the real drawing (a dry run for
    layout engines that move axes; this one moves nothing): the engine is removed first,
    the same PNG bytes with one drawing less.
    """
    fig.tight_layout()
    fig.set_layout_engine(None)
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return Path(path)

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
    ``path``."""
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    pyplot().close(fig)
    return Path(path)

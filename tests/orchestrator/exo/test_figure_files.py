"""``save_figure`` writes the very PNG that matplotlib's ``tight_layout`` + ``savefig``
writes (it only skips savefig's dry-run drawing for the placeholder layout engine)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from orchestrator.exo.figure_files import pyplot, save_figure


def _figure():
    plt = pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(6, 5), sharex=True, squeeze=False)
    t = np.linspace(0.0, 12.0, 2000)
    for k, ax in enumerate(axes.ravel()):
        ax.plot(t, np.sin((k + 1) * t) * 10.0 ** k, lw=1, label=f"θ{k + 1}")
        ax.set_ylabel(f"θ{k + 1} [deg]")
    axes[0, 0].legend(loc="upper right", fontsize=7)
    fig.suptitle("joint tracking")
    return fig


def test_same_png_as_tight_layout_then_savefig(tmp_path: Path) -> None:
    """Byte-identical files, and save_figure's figure draws once in savefig."""
    fig = _figure()
    fig.tight_layout()
    fig.savefig(tmp_path / "reference.png", dpi=70)
    pyplot().close(fig)
    fig = _figure()
    draws = []
    fig.canvas.mpl_connect("draw_event", lambda event: draws.append(event))
    save_figure(fig, tmp_path / "saved.png", dpi=70)
    assert (tmp_path / "saved.png").read_bytes() == (tmp_path / "reference.png").read_bytes()
    assert len(draws) == 1

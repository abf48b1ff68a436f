"""The manual builds: Sphinx turns ``docs/`` (Markdown pages, included benchmark results, the
API reference from the docstrings) into HTML with warnings treated as errors."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_docs_build_without_warnings(tmp_path):
    """``python3 -m sphinx -W --keep-going -b html docs OUT`` exits 0: no broken include,
    link target, image or docstring markup anywhere in the manual."""
    out = tmp_path / "html"
    r = subprocess.run([sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
                        "-d", str(tmp_path / "doctrees"), "docs", str(out)],
                       cwd=ROOT, capture_output=True, text=True, check=False)
    assert r.returncode == 0, r.stderr[-4000:]
    for page in ("index", "plant", "gait", "controllers", "cosim", "walking", "sweeps",
                 "security", "reliability", "development", "api"):
        assert (out / f"{page}.html").is_file(), page
    assert "Measured by" in (out / "plant.html").read_text(encoding="utf-8")  # results included

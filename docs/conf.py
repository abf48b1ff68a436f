"""Sphinx configuration of the exocosim manual (``python3 -m sphinx -W -b html docs out``)."""

from __future__ import annotations

import os
import sys
import types
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
os.environ.setdefault("MPLBACKEND", "Agg")  # importing the plotting modules opens no window

project = "exocosim"
author = "exocosim contributors"
copyright = "2026, exocosim contributors"

extensions = [
    "myst_parser",            # the Markdown pages
    "sphinx.ext.autodoc",     # API reference from the docstrings
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",     # .. math:: in docstrings
    "numpydoc",               # numpydoc docstring sections
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
templates_path = ["_templates"]
# results/ holds the benchmarks' tables, included by the pages, not pages themselves
exclude_patterns = ["_build", "results", "figures/*.py"]

myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3      # [text](page.md#a-heading) links

autosummary_generate = True
autosummary_imported_members = False
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_default_options = {"show-inheritance": True}

numpydoc_show_class_members = False   # autodoc lists the members; no second table
numpydoc_class_members_toctree = False
numpydoc_validation_checks: set[str] = set()  # the docs build is not a docstring linter
numpydoc_xref_param_type = False



def _skip_type_aliases(app, what, name, obj, skip, options):
    """Type aliases such as ``Reference = tuple[...]`` pass for classes but have no signature."""
    return True if isinstance(obj, types.GenericAlias) else None


def setup(app):
    app.connect("autodoc-skip-member", _skip_type_aliases)


html_theme = "furo"
html_title = "exocosim"

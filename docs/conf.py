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
# results/ holds the benchmarks' tables, included by the pages, not pages themselves;
# _generated/ the tables written below from the code at every build
exclude_patterns = ["_build", "results", "_generated", "figures/*.py"]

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



def _fmi3_variables_table() -> None:
    """Write ``_generated/fmi3_variables.md``: the FMI 3 variables of both FMUs, from the
    same tables the FMUs are built from (never stale, never retyped)."""
    from controller_fmu.variables import TABLE as CONTROLLER
    from fmukit.arrays import array_view
    from fmukit.fmi3 import FMI3_TYPES
    from plant_fmu.fmu_variables import TABLE as PLANT

    lines = ["<!-- written by docs/conf.py from the FMUs' variable tables; do not edit -->", ""]
    for fmu, table in (("ExoPlant3", PLANT), ("ExoController3", CONTROLLER)):
        lines += [f"**{fmu}.fmu** (value reference 0: `time`, independent, [s])", "",
                  ("| vr | name | type | dimension | causality | unit | FMI 2 names | "
                   "description |"), "|---|---|---|---|---|---|---|---|"]
        for vr, a in enumerate(array_view(table), start=1):
            first, last = table[a.vrs[0]].name, table[a.vrs[-1]].name
            fmi2 = f"`{first}` … `{last}`" if a.size else f"`{first}`"
            desc = a.description.replace("|", "\\|")
            lines.append(f"| {vr} | `{a.name}` | {FMI3_TYPES[a.type]} | {a.size or ''} | "
                         f"{a.causality} | {a.unit or ''} | {fmi2} | {desc} |")
        lines.append("")
    out = Path(__file__).parent / "_generated" / "fmi3_variables.md"
    out.parent.mkdir(exist_ok=True)
    text = "\n".join(lines)
    if not out.is_file() or out.read_text(encoding="utf-8") != text:
        out.write_text(text, encoding="utf-8")


_fmi3_variables_table()


def _skip_type_aliases(app, what, name, obj, skip, options):
    """Type aliases such as ``Reference = tuple[...]`` pass for classes but have no signature."""
    return True if isinstance(obj, types.GenericAlias) else None


def setup(app):
    app.connect("autodoc-skip-member", _skip_type_aliases)


html_theme = "furo"
html_title = "exocosim"

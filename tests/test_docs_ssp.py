"""docs/ssp.md's exocosim command lines parse with the real command-line parser."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from orchestrator.cli import build_parser

DOC = Path(__file__).resolve().parents[1] / "docs" / "ssp.md"


def _lines() -> list[str]:
    blocks = re.findall(r"^```bash\n(.*?)^```", DOC.read_text(), flags=re.MULTILINE | re.DOTALL)
    return [re.sub(r"\s+#.*$", "", ln).strip() for b in blocks for ln in b.splitlines()
            if ln.strip().startswith("exocosim ")]


def test_doc_shows_export_and_both_run_paths():
    """The page shows export-ssp, run --ssp and simulate FILE.ssp."""
    text = " ".join(_lines())
    assert "export-ssp" in text and "run --ssp" in text and "simulate walk.ssp" in text


@pytest.mark.parametrize("line", _lines())
def test_doc_command_parses(line):
    """Each exocosim command of docs/ssp.md is accepted by the parser."""
    try:
        build_parser().parse_args(shlex.split(line)[1:])
    except SystemExit as exc:
        pytest.fail(f"docs/ssp.md command does not parse ({exc.code}): {line}")

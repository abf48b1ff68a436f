"""The README's and the docs pages' commands are real: the README's Quick start holds two
commands, and every concrete ``exocosim …`` command line in a shell block of the README or of
a page in ``docs/`` parses with the real command-line parser."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from orchestrator.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
PAGES = sorted((ROOT / "docs").glob("*.md"))


def _shell_blocks(text: str) -> list[str]:
    return re.findall(r"^```(?:bash|sh|console)\n(.*?)^```", text, flags=re.MULTILINE | re.DOTALL)


def _command_lines(path: Path = README) -> list[str]:
    lines = []
    for block in _shell_blocks(path.read_text(encoding="utf-8")):
        rows = [ln.strip() for ln in block.splitlines()]
        if any(ln.startswith("$ ") for ln in rows):  # a console transcript: prompts only
            rows = [ln[2:] for ln in rows if ln.startswith("$ ")]
        for line in rows:
            if not line.startswith("exocosim "):
                continue
            line = re.sub(r"\s+#.*$", "", line).strip()
            if any(mark in line for mark in ("[", "…", "...", "|")):
                continue  # a synopsis, not a concrete command
            lines.append(line)
    return lines


def test_quick_start_holds_exactly_two_commands():
    """The first shell block after '## Quick start' has two commands: run the walk, run the tests."""
    text = README.read_text()
    after = text.split("## Quick start", 1)[1]
    block = _shell_blocks(after)[0]
    commands = [ln for ln in block.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    assert len(commands) == 2
    assert "exocosim run" in commands[0]
    assert "pytest" in commands[1]


def test_readme_has_command_examples():
    """The README shows at least one concrete example of every sub-command."""
    shown = {shlex.split(line)[1] for line in _command_lines()}
    commands = set(build_parser()._subparsers._group_actions[0].choices)
    assert commands <= shown, f"commands without an example: {sorted(commands - shown)}"


@pytest.mark.parametrize("line", _command_lines())
def test_readme_command_parses(line):
    """Each concrete command line of the README is accepted by the exocosim parser."""
    try:
        build_parser().parse_args(shlex.split(line)[1:])
    except SystemExit as exc:  # argparse's way of rejecting a line
        pytest.fail(f"README command does not parse ({exc.code}): {line}")


def test_docs_pages_exist_and_show_commands():
    """The docs pages the README links to exist, and together they show concrete commands."""
    linked = set(re.findall(r"\]\((docs/[\w/]+\.md)\)", README.read_text()))
    assert linked and all((ROOT / page).is_file() for page in linked), sorted(linked)
    assert sum(len(_command_lines(page)) for page in PAGES) >= 10


@pytest.mark.parametrize("line", [(p.name, ln) for p in PAGES for ln in _command_lines(p)],
                         ids=lambda v: f"{v[0]}: {v[1]}")
def test_docs_command_parses(line):
    """Each concrete command line of a docs page is accepted by the exocosim parser."""
    page, cmd = line
    try:
        build_parser().parse_args(shlex.split(cmd)[1:])
    except SystemExit as exc:
        pytest.fail(f"{page}: command does not parse ({exc.code}): {cmd}")


def _envelope_totals(table: Path) -> dict[str, tuple[int, int]]:
    """Per law ``(walk_success, clean_walk)`` cell counts of a sweep table's ``all`` rows."""
    out = {}
    for line in table.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) > 7 and cells[1] == "all":
            runs = int(cells[2])
            out[cells[0]] = (round(float(cells[6]) * runs), round(float(cells[7]) * runs))
    return out


def test_readme_harmonic_drive_envelope_counts_are_the_results_tables():
    """The README's harmonic-drive envelope counts (walk_success and clean_walk per law)
    are those of docs/results/envelope_harmonic_drive.md, the table the sweep wrote, and its
    percentages of clean cells for the TDE laws are that table's."""
    t = _envelope_totals(ROOT / "docs" / "results" / "envelope_harmonic_drive.md")
    text = re.sub(r"\s+", " ", README.read_text(encoding="utf-8"))
    (sp, cp), (si, ci), (se, ce) = t["pid"], t["tde-ipid"], t["tde-ipidesmc"]
    assert (f"`walk_success` PID {sp}, TDE-iPID {si}, TDE-iPIDESMC {se} of 64 and "
            f"`clean_walk` **{cp} / {ci} / {ce}**") in text
    assert f"({round(100 * ci / 64)} % and {round(100 * ce / 64)} %)" in text


def test_readme_envelope_table_is_the_results_tables():
    """Each row of the README's envelope table (preset, law: walk_success, clean_walk, fell,
    mean RMS error) is the ``all`` row of the sweep table that preset's envelope wrote
    (docs/results/envelope.md on ideal joints, envelope_harmonic_drive.md on harmonic
    drives)."""
    tables = {"ideal": ROOT / "docs" / "results" / "envelope.md",
              "harmonic-drive": ROOT / "docs" / "results" / "envelope_harmonic_drive.md"}
    laws = {"PID": "pid", "TDE-iPID": "tde-ipid", "TDE-iPIDESMC": "tde-ipidesmc"}
    rows = re.findall(r"^\| (ideal|harmonic-drive) \| (PID|TDE-iPID|TDE-iPIDESMC) \| (\d+) \| "
                      r"(\d+) \| (\d+) \| ([\d.]+) \|$", README.read_text(encoding="utf-8"),
                      flags=re.MULTILINE)
    assert len(rows) == 6
    for preset, law, success, clean, fell, rms in rows:
        for line in tables[preset].read_text(encoding="utf-8").splitlines():
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) > 8 and cells[:2] == [laws[law], "all"]:
                runs = int(cells[2])
                assert (int(success), int(clean), int(fell)) == (
                    round(float(cells[6]) * runs), round(float(cells[7]) * runs),
                    int(cells[4])), (preset, law)
                assert float(rms) == round(float(cells[8]), 2), (preset, law)
                break
        else:
            raise AssertionError(f"no 'all' row for {law} in {tables[preset].name}")

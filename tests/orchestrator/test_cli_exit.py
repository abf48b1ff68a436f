"""The ``exocosim`` console script ends its process with os._exit after main(): the exit
status and every byte it printed still reach the caller."""

from __future__ import annotations

import shutil
import subprocess
import sys

import pytest

from orchestrator.cli import build_parser


def _exocosim(*args: str) -> subprocess.CompletedProcess:
    exe = shutil.which("exocosim")
    cmd = [exe] if exe else [sys.executable, "-m", "orchestrator.cli"]
    return subprocess.run([*cmd, *args], capture_output=True, text=True, timeout=120,
                          check=False)


def test_help_is_printed_whole_and_exits_0():
    """``exocosim --help`` through a pipe: exit 0 and the whole help text argparse formats
    (it ends where argparse's own rendering ends), so nothing is lost in the buffers."""
    r = _exocosim("--help")
    assert r.returncode == 0, r.stderr
    assert r.stdout == build_parser().format_help()


@pytest.mark.parametrize("args, status", [(("run", "--no-such-option"), 2),
                                          (("run", "--config", "/nonexistent/x.toml"), 1)])
def test_usage_and_user_errors_keep_their_status_and_one_line(args, status):
    """A usage error exits 2 with argparse's message; a missing config file exits 1 with one
    line naming the file; no traceback either way."""
    r = _exocosim(*args)
    assert r.returncode == status, r.stderr
    assert "Traceback" not in r.stderr
    if status == 1:
        assert r.stderr.strip().splitlines() == [
            "exocosim run: error: scenario file '/nonexistent/x.toml' does not exist"]
    else:
        assert "unrecognized arguments: --no-such-option" in r.stderr

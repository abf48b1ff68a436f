"""Bad sweep specs and an unreachable scheduler: one-line errors before any run starts."""

from __future__ import annotations

import socket
from pathlib import Path

import pytest

from orchestrator.cli import main

from .conftest import write_base


def _sweep(tmp_path: Path, body: str, *extra: str) -> tuple[int, str, Path]:
    spec = tmp_path / "spec.toml"
    spec.write_text('base = "base.toml"\n' + body)
    out = tmp_path / "out"
    return main(["sweep", str(spec), "--out", str(out), "--workers", "1", *extra]), \
        str(spec), out


@pytest.mark.parametrize("body, words", [
    ('[grid]\n"plant.parameters.no_such_parameter" = [1.0, 2.0]\n',
     ["plant.parameters.no_such_parameter", "SweepJoint.fmu has no parameter"]),
    ('[grid]\n"nosection.key" = [1, 2]\n', ["nosection", "unknown section"]),
    ('[set]\n"master.no_such_key" = 1.0\n', ["master", "no_such_key"]),
    ('[grid]\n"controller.type" = ["pid", "no-such-controller"]\n',
     ["controller.type", "no-such-controller"]),
    ('[grid]\n"plant.parameters.mgl" = []\n', ["grid.plant.parameters.mgl", "empty grid"]),
    ('[grid]\n', ["grid", "empty grid"]),
    ('[grid]\n"plant.parameters.mgl" = { start = 1.0, stop = 2.0, num = 0 }\n',
     ["grid.plant.parameters.mgl", "num"]),
    ('[random]\ncount = 3\n"plant.parameters.b" = { uniform = [1.0, 0.5] }\n',
     ["random.plant.parameters.b", "low < high"]),
    ('[random]\ncount = 3\n"plant.parameters.b" = { normal = [1.0, -0.1] }\n',
     ["random.plant.parameters.b", "std must be > 0"]),
    ('[random]\ncount = 3\n"plant.parameters.b" = { gamma = [1.0, 2.0] }\n',
     ["random.plant.parameters.b", "exactly one of"]),
    ('[random]\ncount = 0\n"plant.parameters.b" = { uniform = [0.0, 1.0] }\n',
     ["random.count", ">= 1"]),
    (('[grid]\n"plant.parameters.mgl" = [1.0]\n[random]\ncount = 2\n'
      '"plant.parameters.mgl" = { uniform = [0.0, 1.0] }\n'), ["plant.parameters.mgl", "twice"]),
    ('[grid]\n"master.step" = [0.001, -0.001]\n', ["master.step", "> 0"]),
    ('[grid]\n"plant..mgl" = [1.0]\n', ["plant..mgl", "dotted path"]),
    ('colour = "red"\n', ["colour", "unknown key"]),
])
def test_bad_spec_is_one_line_error_before_any_run(sweep_fmu, tmp_path, capsys, body, words):
    """Each bad spec exits 1 with one stderr line naming the spec file and the key, and no
    run directory is created (validation precedes the cluster)."""
    write_base(tmp_path, sweep_fmu)
    status, spec, out = _sweep(tmp_path, body)
    err = capsys.readouterr().err.strip()
    assert status == 1
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert spec in err
    for w in words:
        assert w in err
    assert not (out / "runs").exists()


def test_missing_spec_and_missing_base_are_one_line_errors(tmp_path, capsys):
    """A missing spec file or base scenario gives one error line naming the file."""
    assert main(["sweep", str(tmp_path / "nope.toml")]) == 1
    assert "nope.toml" in capsys.readouterr().err
    (tmp_path / "spec.toml").write_text('base = "missing.toml"\n')
    assert main(["sweep", str(tmp_path / "spec.toml"), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "missing.toml" in err


def test_unreachable_scheduler_is_one_line_error_before_any_run(sweep_fmu, tmp_path, capsys):
    """A scheduler address nobody listens on fails within the connect timeout, no runs."""
    write_base(tmp_path, sweep_fmu)
    with socket.socket() as s:  # a port that was free a moment ago
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    address = f"tcp://127.0.0.1:{port}"
    status, _, out = _sweep(tmp_path, '[grid]\n"plant.parameters.mgl" = [1.0, 2.0]\n',
                            "--scheduler", address, "--connect-timeout", "1")
    err = capsys.readouterr().err.strip()
    assert status == 1 and len(err.splitlines()) == 1
    assert address in err and "cannot connect" in err
    assert not (out / "runs").exists()


def test_dry_run_validates_and_lists_runs_without_running(sweep_fmu, tmp_path, capsys):
    """--dry-run prints one line per run and the count, and writes no results."""
    write_base(tmp_path, sweep_fmu)
    status, _, out = _sweep(tmp_path, '[grid]\n"plant.parameters.mgl" = [1.0, 2.0, 3.0]\n',
                            "--dry-run")
    lines = capsys.readouterr().out.strip().splitlines()
    assert status == 0 and len(lines) == 4
    assert lines[-1] == "3 runs valid (3 grid points × 1 draws)"
    assert "plant.parameters.mgl=2.0" in lines[1] and not out.exists()


@pytest.mark.parametrize(("options", "words"), [
    (["--retries", "-1"], ["--retries", ">= 0", "-1"]),
    (["--retry-failed"], ["--retry-failed", "--resume"]),
])
def test_bad_retry_options_are_one_line_errors_before_any_run(sweep_fmu, tmp_path, capsys,
                                                              options, words):
    """A negative --retries, or --retry-failed without --resume, exits 1 with one line
    naming the option, before any run."""
    write_base(tmp_path, sweep_fmu)
    status, _, out = _sweep(tmp_path, '[grid]\n"plant.parameters.mgl" = [1.0]\n', *options)
    err = capsys.readouterr().err.strip()
    assert status == 1 and len(err.splitlines()) == 1 and "Traceback" not in err
    for w in words:
        assert w in err
    assert not (out / "runs").exists()

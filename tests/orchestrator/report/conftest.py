"""Fixtures of the report tests: short real walks through the real plant FMU, written by the
real command line, and a headless Chromium driven by Playwright.

The browser is Debian's ``chromium`` (``.ci/run`` installs it when missing); Playwright's own
browser downloads are never used. Screenshots go to ``$EXOCOSIM_ARTIFACTS/report`` (default
``test-artifacts/report`` in the repository).
"""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

REPO = Path(__file__).resolve().parents[3]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync")
SHORT_WALK = ("--steps", "2", "--no-figures")
"""Options of the short walk: 2 steps (4 swings planned with the start and stop), 5.6 s."""


def exocosim(*args: str | Path, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run the ``exocosim`` command line of this checkout; its completed process."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run([sys.executable, "-m", "orchestrator.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, cwd=REPO, env=env,
                          check=False)


def _config(directory: Path, fmu: Path, extra: str = "") -> Path:
    path = directory / "walk.toml"
    path.write_text(f'[plant]\nfmu = "{fmu}"\n{extra}')
    return path


@pytest.fixture(scope="session")
def walk_dir(plant_fmu_path: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A short real walk written by ``exocosim run --report`` (with a push at 1.5 s)."""
    d = tmp_path_factory.mktemp("walk")
    cfg = _config(d, plant_fmu_path, "[disturbance]\npush_force = 40.0\npush_time = 1.5\n")
    r = exocosim("run", "--config", cfg, *SHORT_WALK, "--out", d / "short_walk", "--report")
    assert r.returncode == 0, r.stderr
    return d / "short_walk"


@pytest.fixture(scope="session")
def compare_dir(plant_fmu_path: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The three laws on the short walk by ``exocosim compare --report``."""
    d = tmp_path_factory.mktemp("compare")
    cfg = _config(d, plant_fmu_path)
    r = exocosim("compare", "--config", cfg, *SHORT_WALK, "--out", d / "out", "--report")
    assert r.returncode == 0, r.stderr
    return d / "out"


@pytest.fixture(scope="session")
def artifacts() -> Path:
    """Directory of the saved screenshots."""
    d = Path(os.environ.get("EXOCOSIM_ARTIFACTS", REPO / "test-artifacts")) / "report"
    d.mkdir(parents=True, exist_ok=True)
    return d


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """Headless Debian Chromium under Playwright."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=list(CHROMIUM_ARGS))
        yield b
        b.close()


class OpenReport:
    """A report open in a page, with the console errors seen so far."""

    def __init__(self, browser: Any, path: Path) -> None:
        self.page = browser.new_page(viewport={"width": 1400, "height": 1500})
        self.errors: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text)
                     if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.goto(path.resolve().as_uri())
        self.page.wait_for_function("window.exoReport && window.exoReport.ready",
                                    timeout=60000)

    def seek(self, t: float) -> None:
        """Move the timeline to ``t`` [s] and wait until the scene is drawn."""
        self.page.evaluate("t => window.exoReport.seek(t)", t)
        self.page.wait_for_timeout(300)

    def scene_png(self) -> bytes:
        """Screenshot of the 3D scene's element."""
        return self.page.locator("#scene3d").screenshot()


@pytest.fixture(scope="module")
def open_report(browser: Any) -> Any:
    """``open_report(path) -> OpenReport``; pages are closed after the module."""
    pages: list[OpenReport] = []

    def _open(path: Path) -> OpenReport:
        pages.append(OpenReport(browser, path))
        return pages[-1]
    yield _open
    for p in pages:
        p.page.close()


@pytest.fixture(scope="session")
def sweep_dir(plant_fmu_path: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A real sweep of two 1.5 s walks (PID, TDE-iPIDESMC; payload 0 kg, the plot's x)
    keeping every run's results and writing its figure, then ``exocosim view`` of it."""
    d = tmp_path_factory.mktemp("sweep")
    _config(d, plant_fmu_path, "[gait]\nsteps = 2\n[master]\nstop_time = 1.5\n"
                               "[output]\nfigures = false\n")
    (d / "spec.toml").write_text('base = "walk.toml"\nresults = "all"\n[grid]\n'
                                 '"controller.type" = ["pid", "tde-ipidesmc"]\n'
                                 '"plant.parameters.payload_mass" = [0.0]\n')
    r = exocosim("sweep", d / "spec.toml", "--out", d / "out", "--workers", "1")
    assert r.returncode == 0, r.stderr
    r = exocosim("view", d / "out", "--no-open")
    assert r.returncode == 0, r.stderr
    return d / "out"


@pytest.fixture(scope="session")
def fall_dir(plant_fmu_path: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A walk pushed over (500 N for 0.2 s at 1 s; falls near 2.1 s) by ``run --report``,
    which exits 1 for the fall and still writes the report."""
    d = tmp_path_factory.mktemp("fall")
    cfg = _config(d, plant_fmu_path, "[disturbance]\npush_force = 500.0\npush_time = 1.0\n"
                                     "push_duration = 0.2\n[master]\nstop_time = 3.0\n")
    r = exocosim("run", "--config", cfg, *SHORT_WALK, "--out", d / "out", "--report")
    assert r.returncode == 1 and "fallen" in r.stderr, r.stderr
    return d / "out"

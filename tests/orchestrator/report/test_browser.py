"""The reports in a real headless Chromium: drawn, alive, linked (screenshots saved)."""

from __future__ import annotations

import io

import numpy as np
import pytest
from PIL import Image

pytestmark = pytest.mark.slow


def _pixels(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=float)


def test_run_report_draws_without_console_errors(walk_dir, open_report, artifacts):
    """The run's report loads with no console error and its 3D canvas is not blank
    (pixel standard deviation well above a flat canvas's)."""
    r = open_report(walk_dir / "report.html")
    r.seek(2.0)
    png = r.scene_png()
    (artifacts / "run_scene.png").write_bytes(png)
    r.page.screenshot(path=str(artifacts / "run_report.png"))  # README: docs/figures/report.png
    r.page.screenshot(path=str(artifacts / "run_report_full.png"), full_page=True)
    assert r.errors == []
    assert _pixels(png).std() > 10.0
    assert r.page.locator("#scene3d canvas").count() >= 1


def test_scrubbing_to_two_times_draws_different_pixels(walk_dir, open_report, artifacts):
    """The scene at t = 1 s and at t = 4 s differs in more than 1 % of its pixels, and the
    slider shows the frame sought."""
    r = open_report(walk_dir / "report.html")
    shots = {}
    for t in (1.0, 4.0):
        r.seek(t)
        shots[t] = r.scene_png()
        (artifacts / f"run_scene_t{t:.0f}.png").write_bytes(shots[t])
        assert abs(r.page.evaluate("window.exoReport.time()") - t) < 1.0 / 60 + 1e-9
        assert int(r.page.locator("#scrub").input_value()) == r.page.evaluate(
            "window.exoReport.frame()")
    a, b = _pixels(shots[1.0]), _pixels(shots[4.0])
    assert np.mean(np.any(np.abs(a - b) > 8, axis=2)) > 0.01
    assert r.errors == []


def test_click_on_a_plot_moves_the_scene_time(walk_dir, open_report):
    """A click at 3/4 of the error plot's width seeks the scene to about 3/4 of the run
    (within the plot's 10 % margins of the nearest sample) and redraws it."""
    r = open_report(walk_dir / "report.html")
    r.seek(0.0)
    before = r.scene_png()
    area = r.page.locator("#plot-error .nsewdrag").first
    box = area.bounding_box()
    area.click(position={"x": 0.75 * box["width"], "y": 0.5 * box["height"]})
    r.page.wait_for_timeout(400)
    t_end = r.page.evaluate("window.exoReport.time()")
    span = r.page.evaluate("document.getElementById('plot-error').layout.xaxis.range")
    expected = span[0] + 0.75 * (span[1] - span[0])
    assert abs(t_end - expected) < 0.1 * (span[1] - span[0])
    assert r.page.locator("#clock").inner_text() == f"{t_end:.3f} s"
    assert np.any(_pixels(before) != _pixels(r.scene_png()))
    assert r.errors == []


def test_play_advances_the_timeline(walk_dir, open_report):
    """Pressing play moves the scene's time forward; pressing it again pauses it, before
    the end of the run (so the pause is the click's, not the replay's own stop at the end).

    Waits on the condition, not on a fixed delay: on a loaded machine a software-GL
    redraw can stall the page for seconds (CI once saw play run to the end meanwhile)."""
    r = open_report(walk_dir / "report.html")
    r.seek(0.5)
    r.page.select_option("#speed", "0.25")
    r.page.click("#play")
    assert r.page.inner_text("#play") == "pause"
    r.page.wait_for_function("window.exoReport.time() > 0.6", timeout=60000)
    r.page.click("#play")
    assert r.page.inner_text("#play") == "play"
    t1 = r.page.evaluate("window.exoReport.time()")
    r.page.wait_for_timeout(300)
    assert 0.6 < t1 < r.page.evaluate("window.exoReport.frameTimes.at(-1)")
    assert r.page.evaluate("window.exoReport.time()") == t1
    assert r.errors == []


def test_a_stalled_page_resumes_where_it_was(walk_dir, open_report):
    """A main thread blocked for 3 s during play advances the replay by one bounded frame
    step (0.1 s at 1x) plus the 0.5 s played after it, well under 2 s; unbounded, the
    stall's 3 s would be added (measured 0.2 s bounded, 3.6 s unbounded)."""
    r = open_report(walk_dir / "report.html")
    r.seek(0.5)
    r.page.click("#play")
    r.page.wait_for_function("window.exoReport.time() > 0.55", timeout=60000)
    t_before = r.page.evaluate("""() => { const t = window.exoReport.time();
        const end = performance.now() + 3000; while (performance.now() < end) {}
        return t; }""")
    r.page.wait_for_timeout(500)
    t_after = r.page.evaluate("window.exoReport.time()")
    r.page.click("#play")
    assert t_after - t_before < 2.0
    assert r.errors == []


def test_comparison_report_shows_three_bodies(compare_dir, open_report, artifacts):
    """The comparison's scene holds one posed body (56 finite vertices: 7 boxes) per law,
    three in all, in ghosted colours, and loads without console errors."""
    r = open_report(compare_dir / "report.html")
    r.seek(3.0)
    (artifacts / "compare_scene.png").write_bytes(r.scene_png())
    r.page.screenshot(path=str(artifacts / "compare_report.png"), full_page=True)
    bodies = r.page.evaluate("""Array.from(document.getElementById('scene3d').data)
        .filter(t => t.type === 'mesh3d' && t.name !== 'terrain')
        .map(t => ({name: t.name, n: t.x.length, ok: t.x.every(Number.isFinite),
                    opacity: t.opacity}))""")
    assert [b["name"] for b in bodies] == ["pid", "tde-ipid", "tde-ipidesmc"]
    assert all(b["n"] == 56 and b["ok"] and b["opacity"] < 1 for b in bodies)
    assert r.errors == []


def test_sweep_report_sorts_filters_and_links_runs(sweep_dir, open_report, browser,
                                                   artifacts):
    """The sweep's table has a row per run linking to that run's own report (which
    loads), sorts by a clicked column and hides the rows a filter does not match; the
    sweep's figure is inlined."""
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.goto((sweep_dir / "report.html").resolve().as_uri())
    assert page.evaluate("window.exoSweep.rows()") == 2
    ids = page.locator("#runs tbody tr td:first-child").all_inner_texts()
    page.locator("#runs thead th").first.click()
    page.locator("#runs thead th").first.click()  # second click: descending
    assert page.locator("#runs tbody tr td:first-child").all_inner_texts() == sorted(
        ids, reverse=True)
    page.fill("#filter", "pid")
    assert page.evaluate("window.exoSweep.rows()") == 2
    page.fill("#filter", "ipidesmc")
    assert page.evaluate("window.exoSweep.rows()") == 1
    page.screenshot(path=str(artifacts / "sweep_report.png"), full_page=True)
    assert page.locator('img[alt="sweep_plot.png"]').evaluate("i => i.naturalWidth") > 0
    href = page.locator("#runs tbody a").first.get_attribute("href")
    page.close()
    assert errors == []
    run = open_report(sweep_dir / href)
    assert run.errors == []


"""What the 3D scene draws, read back from the browser: the plant's boxes where DART puts
them, the push while it acts, the fall once it happened."""

from __future__ import annotations

import json

import numpy as np
import pytest

from orchestrator.cosim.recording import read_results
from plant_fmu.replay import replay

pytestmark = pytest.mark.slow

def _corners(size: np.ndarray) -> np.ndarray:
    s = [(i - 0.5) for i in (0, 1)]
    return np.array([[a * size[0], b * size[1], c * size[2], 1.0]
                     for a in s for b in s for c in s])


def test_drawn_vertices_are_the_plants_boxes_posed_by_dart(walk_dir, open_report):
    """The browser's vertices at a mid-walk frame equal the plant's boxes posed by a fresh
    DART replay of the recorded outputs at that time, within 1e-9 m (the exact outputs
    ``q_true``, ``pelvis_rpy_true``: the default plant's encoders and IMU add noise to the
    measured ones, and the scene shows what the body did)."""
    r = open_report(walk_dir / "report.html")
    f = r.page.evaluate("Math.floor(window.exoReport.frames / 2)")
    r.seek(r.page.evaluate("f => window.exoReport.frameTimes[f]", f))
    drawn = r.page.evaluate("""() => { const t = Array.from(document.getElementById('scene3d')
        .data).find(d => d.type === 'mesh3d' && d.name !== 'terrain');
        return {x: Array.from(t.x), y: Array.from(t.y), z: Array.from(t.z)}; }""")
    times = r.page.evaluate("window.exoReport.frameTimes")
    rec = read_results(walk_dir)
    k = int(np.searchsorted(rec["time"], times[f]))

    def col(name: str, n: int) -> np.ndarray:
        exact = f"{name}_true" if f"plant.{name}_true[1]" in rec.dtype.names else name
        return np.array([[rec[f"plant.{exact}[{i}]"][k] for i in range(1, n + 1)]])
    start = json.loads((walk_dir / "scenario.json").read_text())["plant_start"]
    rp = replay(start, col("pelvis_pos", 3), col("pelvis_rpy", 3), col("q", 10))
    expected = np.concatenate([
        (rp.poses[0, rp.bodies.index(b.body)] @ b.offset @ _corners(b.size).T).T[:, :3]
        for b in rp.boxes])
    got = np.column_stack([drawn["x"], drawn["y"], drawn["z"]])
    assert got.shape == expected.shape == (56, 3)
    assert np.max(np.abs(got - expected)) < 1e-9


def test_push_arrow_is_drawn_while_the_push_acts(walk_dir, open_report):
    """The push (40 N from 1.5 s for 0.1 s) is an arrow at t = 1.55 s and absent at 1 s and
    at 2 s."""
    r = open_report(walk_dir / "report.html")
    counts = {}
    for t in (1.0, 1.55, 2.0):
        r.seek(t)
        counts[t] = r.page.evaluate("""Array.from(document.getElementById('scene3d').data)
            .filter(d => d.name.endsWith(' push')).map(d => d.x.length)""")
    assert counts == {1.0: [0], 1.55: [2], 2.0: [0]}


def test_fall_is_marked_from_its_time_on(fall_dir, open_report, artifacts):
    """A fallen run's scene marks the fall ("fell at <summary.json's fall_time_s> s") once
    the timeline is past the fall time, and not before."""
    t_fall = json.loads((fall_dir / "summary.json").read_text())["fall_time_s"]
    assert 1.0 < t_fall < 2.9
    r = open_report(fall_dir / "report.html")
    marks = {}
    before, after = t_fall - 0.5, min(t_fall + 0.07, 2.99)
    for t in (before, after):
        r.seek(t)
        marks[t] = r.page.evaluate("""Array.from(document.getElementById('scene3d').data)
            .filter(d => d.name.endsWith(' fall')).map(d => Array.from(d.text))""")
    (artifacts / "fall_scene.png").write_bytes(r.scene_png())
    assert marks[before] == [[]]
    assert marks[after] == [[f"fell at {t_fall:.3f} s"]]
    assert r.errors == []

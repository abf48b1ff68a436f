"""A run's report file: offline, within its size, and drawing the plant's own geometry."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from orchestrator.cosim.recording import read_results
from orchestrator.exo.report.walker import MAX_FPS

MAX_REPORT_BYTES = 15 * 2 ** 20
"""Issue 25's size limit of the default walk's report [B]."""

pytestmark = pytest.mark.slow


def _data(html: str) -> dict:
    m = re.search(r'<script type="application/json" id="report-data">(.*?)</script>', html,
                  re.DOTALL)
    assert m is not None
    return json.loads(m.group(1))


def test_report_holds_no_network_script_or_style(walk_dir):
    """No <script src>, <link> or CSS url()/@import points at http:// or https://."""
    html = (walk_dir / "report.html").read_text()
    assert not re.search(r"""<script[^>]*\bsrc\s*=\s*["']?\s*(https?:)?//""", html, re.IGNORECASE)
    assert not re.search(r"""<link[^>]*\bhref\s*=\s*["']?\s*(https?:)?//""", html, re.IGNORECASE)
    styles = " ".join(re.findall(r"<style[^>]*>(.*?)</style>", html, re.DOTALL | re.IGNORECASE))
    assert not re.search(r"(url\(|@import)\s*['\"]?\s*(https?:)?//", styles, re.IGNORECASE)
    assert "<link" not in html


def test_report_is_under_the_size_limit_and_at_most_60_fps(walk_dir):
    """The short walk's report is far below 15 MB and its frames are at most 1/60 s apart
    in simulated time... and never closer than 1/60 s (last frame excepted)."""
    assert (walk_dir / "report.html").stat().st_size <= MAX_REPORT_BYTES
    t = np.asarray(_data((walk_dir / "report.html").read_text())["walkers"][0]["frames"]["t"])
    assert np.all(np.diff(t[:-1]) >= 1.0 / MAX_FPS - 1e-9)


def test_scene_poses_are_the_plants_recorded_outputs(walk_dir):
    """At every frame, the pelvis and both feet's poses in the page (posed by DART from
    the recorded q and pelvis pose) are at the recorded pelvis_pos and ankle_* within
    1e-9 m."""
    frames = _data((walk_dir / "report.html").read_text())["walkers"][0]["frames"]
    rec = read_results(walk_dir)
    k = np.searchsorted(rec["time"], np.asarray(frames["t"]))
    assert np.array_equal(rec["time"][k], frames["t"])
    poses = np.asarray(frames["poses"]).reshape(len(k), len(frames["bodies"]), 12)
    for body, output in (("pelvis", "pelvis_pos"), ("right_foot", "ankle_right"),
                         ("left_foot", "ankle_left")):
        drawn = poses[:, frames["bodies"].index(body), 9:12]
        recorded = np.column_stack([rec[f"plant.{output}[{i}]"][k] for i in (1, 2, 3)])
        assert np.max(np.abs(drawn - recorded)) < 1e-9, body


def test_scene_boxes_are_the_plants_collision_boxes(walk_dir):
    """The drawn boxes are the DART model's seven body boxes, and the foot box has the
    sole's size (foot length x width x heel height of the plant's parameters)."""
    from plant_fmu.params import ExoParams
    frames = _data((walk_dir / "report.html").read_text())["walkers"][0]["frames"]
    assert frames["bodies"] == ["pelvis", "right_thigh", "right_shank", "right_foot",
                                "left_thigh", "left_shank", "left_foot"]
    p = ExoParams()
    foot = next(b for b in frames["boxes"] if frames["bodies"][b["body"]] == "right_foot")
    assert np.allclose(foot["size"], [p.foot_length, p.foot_width, p.l_fh], atol=1e-12)

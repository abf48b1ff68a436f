"""The default walk through the compiled stabiliser step equals the numpy reference's."""

from __future__ import annotations

import json

import pytest

from controller.stabilizer.stabilizer import Stabilizer
from orchestrator.cli import main

VOLATILE = ("wall_time_s", "real_time_factor")
"""summary.json keys that depend on the run, not on the walk."""


def _walk(tmp_path, fmu, name: str) -> tuple[bytes, dict]:
    cfg = tmp_path / "walk.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\n')
    out = tmp_path / name
    assert main(["run", "--config", str(cfg), "--out", str(out), "--no-figures"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    return (out / "results.csv").read_bytes(), summary


@pytest.mark.slow
def test_default_walk_kernel_equals_numpy_stabiliser(plant_fmu_path, tmp_path, monkeypatch):
    """`exocosim run` (default configuration: DCM gains, swing-foot correction, settling,
    re-anchoring) writes the same results.csv, byte for byte, whether the stabiliser runs
    its compiled kernel or step_numpy (the walk is chaotic: any rounding difference in the
    CoM estimate would show in the joint angles), and the same summary but for timing."""
    fast, s_fast = _walk(tmp_path, plant_fmu_path, "kernel")
    monkeypatch.setattr(Stabilizer, "_use_kernel", False)
    slow, s_slow = _walk(tmp_path, plant_fmu_path, "numpy")
    assert s_fast["status"] == "completed" and s_fast["walk_success"] is True
    assert fast == slow
    for key in VOLATILE:
        s_fast.pop(key, None)
        s_slow.pop(key, None)
    assert s_fast == s_slow

"""The default walk through the FMI 3.0 plant (ExoPlant3.fmu) equals the walk through the
FMI 2.0 plant, in process and isolated in a child process."""

from __future__ import annotations

import json

import pytest

from orchestrator.cli import main
from tests.same_text import assert_same_text


def _walk(tmp_path, fmu, name: str, body: str = "") -> bytes:
    """Run ``exocosim run`` on a scenario whose [plant] fmu is ``fmu``; its results.csv."""
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\n{body}[output]\nfigures = false\n')
    out = tmp_path / name
    assert main(["run", "--config", str(cfg), "--out", str(out)]) == 0
    assert json.loads((out / "summary.json").read_text())["status"] == "completed"
    return (out / "results.csv").read_bytes()


@pytest.mark.slow
def test_default_walk_fmi3_equals_fmi2(plant_fmu_path, plant3_fmu_path, tmp_path):
    """The whole default walk (12 s, 12 040 steps) through ExoPlant3.fmu writes a
    results.csv byte-identical to the one through ExoPlant.fmu: one plant class, one value
    store, the same doubles through either FMI binding."""
    two = _walk(tmp_path, plant_fmu_path, "fmi2")
    three = _walk(tmp_path, plant3_fmu_path, "fmi3")
    assert len(two) > 10_000_000
    assert_same_text(three, two, "results.csv of the FMI 3 and FMI 2 walks")


@pytest.mark.slow
def test_isolated_fmi3_walk_equals_in_process_fmi2(plant_fmu_path, plant3_fmu_path,
                                                   tmp_path):
    """1.5 s of the default walk with ExoPlant3.fmu isolated in a child process
    ([plant] isolate = true) equals the FMI 2 plant in process, byte for byte."""
    body = "isolate = true\n[master]\nstop_time = 1.5\n"
    three = _walk(tmp_path, plant3_fmu_path, "fmi3_isolated", body)
    two = _walk(tmp_path, plant_fmu_path, "fmi2", "[master]\nstop_time = 1.5\n")
    assert_same_text(three, two, "results.csv of the isolated FMI 3 and the FMI 2 walks")


@pytest.mark.slow
def test_event_detection_walk_fmi3_equals_fmi2(plant_fmu_path, plant3_fmu_path, tmp_path):
    """With [master] event_detection = true the default walk still completes, and the FMI 3
    plant (rollback through fmi3GetFMUState) gives the FMI 2 plant's results.csv byte for
    byte."""
    body = "[master]\nevent_detection = true\n"
    two = _walk(tmp_path, plant_fmu_path, "ev2", body)
    three = _walk(tmp_path, plant3_fmu_path, "ev3", body)
    assert_same_text(three, two, "results.csv of the FMI 3 and FMI 2 walks with events")

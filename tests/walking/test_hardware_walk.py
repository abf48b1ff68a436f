"""The default walk on the hardware-like plant (``[plant] actuators = "harmonic-drive"``)
through the real plant FMU, with each law's packaged harmonic-drive gains
(controller/tuning_harmonic-drive.toml): the measured outcome of docs/plant.md."""

from __future__ import annotations

import numpy as np
import pytest

from orchestrator.exo.scenario import run_scenario, scenario_from_mapping

pytestmark = pytest.mark.slow


def _walk(kind: str, **plant: object) -> dict:
    doc = {"plant": {"actuators": "harmonic-drive", **plant},
           "controller": {"type": kind}, "output": {"figures": False}}
    return run_scenario(scenario_from_mapping(doc)).summary


@pytest.fixture(scope="module")
def hd() -> dict[str, dict]:
    return {k: _walk(k) for k in ("pid", "tde-ipid", "tde-ipidesmc")}


def test_pid_walks_the_default_walk_on_harmonic_drives(hd: dict[str, dict]) -> None:
    """PID completes the 12 s walk; its tracking error against the stabilised reference
    stays near the measured 3.5 mrad RMS (mean over joints; < 6 mrad)."""
    s = hd["pid"]
    assert s["status"] == "completed" and s["walk_success"] and s["actuators"] == \
        "harmonic-drive"
    assert np.mean(s["tracking_rms_error_rad"]) < 6e-3


@pytest.mark.parametrize("kind", ["tde-ipid", "tde-ipidesmc"])
def test_tde_laws_fall_on_harmonic_drives(hd: dict[str, dict], kind: str) -> None:
    """Both TDE laws fall before the end (measured 6.6 s and 8.7 s here), with a larger
    error against the plan than PID's over the time they walked."""
    s = hd[kind]
    assert s["status"] == "fallen" and not s["walk_success"]
    assert 3.0 < s["fall_time_s"] < 11.5
    assert np.mean(s["rms_error_rad"]) > 1.5 * np.mean(hd["pid"]["rms_error_rad"])


def test_energy_is_reported_for_the_delivered_torque(hd: dict[str, dict]) -> None:
    """energy_total_J is the sum of the per-joint ∫|τ·q̇|dt, positive (measured 4.2 kJ for
    PID's 12 s walk)."""
    s = hd["pid"]
    assert s["energy_total_J"] == pytest.approx(sum(s["energy_J"]))
    assert 1.5e3 < s["energy_total_J"] < 1.0e4


def test_without_the_torque_lag_tde_ipidesmc_walks() -> None:
    """The torque lag is what ends TDE-iPIDESMC's walk: with torque_time_constant = 0 and
    everything else harmonic-drive it completes the walk (the ablation of docs/plant.md)."""
    s = _walk("tde-ipidesmc", parameters={"torque_time_constant": 0.0})
    assert s["status"] == "completed" and s["walk_success"]


def test_dart_joint_damping_keeps_contact_stable() -> None:
    """DART's (implicit) joint damping does not destabilise contact: the ideal default walk
    with 10 N·m·s/rad on every joint walks, mean RMS error near the undamped 3.4 mrad
    (measured 3.47 mrad; < 4 mrad)."""
    damping = {f"joint_damping[{i}]": 10.0 for i in range(1, 11)}
    doc = {"plant": {"parameters": damping}, "output": {"figures": False}}
    s = run_scenario(scenario_from_mapping(doc)).summary
    assert s["status"] == "completed" and s["walk_success"]
    assert np.mean(s["rms_error_rad"]) < 4e-3

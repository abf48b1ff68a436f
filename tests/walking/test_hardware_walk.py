"""The default walk on the hardware-like plant (``[plant] actuators = "harmonic-drive"``)
through the real plant FMU, with each law's packaged harmonic-drive gains
(controller/tuning_harmonic-drive.toml): the measured outcome of docs/plant.md, with
thresholds outside what a 1e-12 rad start perturbation moves."""

from __future__ import annotations

import numpy as np
import pytest

from orchestrator.exo.scenario import run_scenario, scenario_from_mapping

pytestmark = pytest.mark.slow

KINDS = ("pid", "tde-ipid", "tde-ipidesmc")


def _walk(kind: str, actuators: str = "harmonic-drive", **plant: object) -> dict:
    doc = {"plant": {"actuators": actuators, **plant},
           "controller": {"type": kind}, "output": {"figures": False}}
    return run_scenario(scenario_from_mapping(doc)).summary


@pytest.fixture(scope="module")
def hd() -> dict[str, dict]:
    return {k: _walk(k) for k in KINDS}


@pytest.mark.parametrize("kind", KINDS)
def test_every_law_walks_the_default_walk_on_harmonic_drives(hd: dict[str, dict],
                                                             kind: str) -> None:
    """With the nominal model's reflected inertia and its harmonic-drive gains every law
    completes the 12 s walk, every planned swing landed."""
    s = hd[kind]
    assert s["status"] == "completed" and s["walk_success"]
    assert s["actuators"] == "harmonic-drive"


@pytest.mark.parametrize("kind", ("tde-ipid", "tde-ipidesmc"))
def test_tde_laws_walk_the_default_walk_without_stumbles_on_harmonic_drives(
        hd: dict[str, dict], kind: str) -> None:
    """Both TDE laws' default walk has no extra touchdown, at most one unplanned lift
    shorter than 0.05 s, landings within 2 cm and the pelvis above 99 % of its height;
    TDE-iPID's is a ``clean_walk``. Measured in 8 variants (the start as planned and moved
    by ±1e-12, 3e-12 rad, under the Haswell and SkylakeX kernels): TDE-iPID clean in all 8,
    TDE-iPIDESMC in 7 (the eighth one 0.031 s lift just after a touchdown); landing error at
    most 0.008 m, pelvis fraction ≥ 0.998. Before the start and stop gait kept both feet
    loaded in double support (``GaitPlan.min_ds_margin``) the start's push toward the first
    swing foot unloaded the stance foot: 1-3 lifts of 0.031-0.052 s in every start."""
    s = hd[kind]
    seen = {k: s[k] for k in ("unplanned_lifts", "unplanned_lift_max_s", "extra_touchdowns",
                              "landing_error_max_m")}
    assert s["extra_touchdowns"] == 0 and s["unplanned_lifts"] <= 1, seen
    assert s["unplanned_lift_max_s"] < 0.05, seen
    assert s["landing_error_max_m"] < 0.02 and s["min_pelvis_height_fraction"] > 0.99
    if kind == "tde-ipid":
        assert s["clean_walk"] is True, seen


def test_tde_laws_follow_the_plan_better_than_pid_on_harmonic_drives(
        hd: dict[str, dict]) -> None:
    """Against the plan, both TDE laws' mean RMS error is under 0.7 of PID's (ratios
    measured 0.51–0.60 over the start as planned and moved by ±1e-12, 3e-12 rad;
    TDE-iPIDESMC 0.26°, TDE-iPID 0.27°, PID 0.45–0.51°; before the stabiliser filtered the
    IMU attitude 0.60–0.88°, 0.62–0.68° and 1.19–1.37°)."""
    e = {k: np.mean(hd[k]["rms_error_rad"]) for k in KINDS}
    assert e["tde-ipidesmc"] < 0.7 * e["pid"] and e["tde-ipid"] < 0.7 * e["pid"]


def test_tde_laws_spend_less_energy_than_pid_on_harmonic_drives(
        hd: dict[str, dict]) -> None:
    """energy_total_J is the sum of the per-joint ∫|τ·q̇|dt; both TDE laws' is under 0.8 of
    PID's (measured 2.52–2.62 kJ against 3.72–3.83 kJ, ratios 0.66–0.70, over the start as
    planned and moved by ±1e-12, 3e-12 rad)."""
    for k in KINDS:
        assert hd[k]["energy_total_J"] == pytest.approx(sum(hd[k]["energy_J"]))
    assert max(hd[k]["energy_total_J"] for k in ("tde-ipid", "tde-ipidesmc")) < \
        0.8 * hd["pid"]["energy_total_J"]


def test_dart_joint_damping_keeps_contact_stable() -> None:
    """DART's (implicit) joint damping does not destabilise contact: the ideal default walk
    with 10 N·m·s/rad on every joint walks, mean RMS error near the undamped 3.4 mrad
    (measured 3.47 mrad; < 4 mrad)."""
    damping = {f"joint_damping[{i}]": 10.0 for i in range(1, 11)}
    s = _walk("tde-ipidesmc", "ideal", parameters=damping)
    assert s["status"] == "completed" and s["walk_success"]
    assert np.mean(s["rms_error_rad"]) < 4e-3


def _limited(kind: str, bits: int, delay: float) -> dict:
    params = {f"encoder_bits[{i}]": bits for i in range(1, 11)}
    return _walk(kind, parameters={**params, "actuation_delay": delay})


def test_a_12_bit_encoder_ends_the_tde_laws_not_pid() -> None:
    """The TDE laws' acceleration estimate from a 12-bit encoder (2π/4096 rad over 1 ms²:
    1.5e3 rad/s² per count) ends their walk within 2 s (measured 1.2–1.5 s at every delay
    of examples/hardware_limits.toml); PID, which uses no acceleration, walks."""
    for kind in ("tde-ipid", "tde-ipidesmc"):
        s = _limited(kind, 12, 0.0)
        assert s["status"] == "fallen" and s["fall_time_s"] < 2.0, kind
    assert _limited("pid", 12, 0.0)["walk_success"]


def test_a_3_ms_delay_ends_pid_not_tde_ipid() -> None:
    """With a 3 ms command delay PID falls (measured 4.5–7.1 s over 12–19 bit; it walks
    2 ms from 12 to 16 bit since the stabiliser filters the IMU attitude,
    docs/results/hardware_limits.md) while TDE-iPID walks with 14 and 16 bit encoders
    (14 bit: the cell that walked both before and after the attitude filter)."""
    s = _limited("pid", 14, 0.003)
    assert s["status"] == "fallen" and s["fall_time_s"] < 9.0
    assert _limited("tde-ipid", 14, 0.003)["walk_success"]


def test_heel_off_keeps_the_rear_ankle_off_its_stop_going_down_stairs() -> None:
    """exocosim run --terrain stairs_down (4 stairs of 0.10 m down, the default harmonic
    drives), TDE-iPIDESMC, the first double support on the stairs (5.0-5.6 s, the rear foot
    on the ground, the front foot on the first tread). With the rear foot's heel-off
    (gait.stair_heel_off = 0.3 rad) its ankle pitch (joint 2) stays below its 0.8 rad stop:
    measured 0.773-0.781 rad in 8 starts (q0 perturbed by 0 to ±5e-12 rad) under both BLAS
    kernels with numba generic, its torque at the 200 N·m limit in 14-23 % of the samples.
    Flat-footed it sat on the stop in 79 % and at the torque limit in 70 %, and the walk
    fell at 6.5 s. (Later the walk is chaotic: it completes in 6 of 8 starts here and
    3 of 8 under the other kernel, so walk_success is not asserted.)"""
    doc = {"plant": {"actuators": "harmonic-drive", "terrain": "stairs_down"},
           "controller": {"type": "tde-ipidesmc"}, "output": {"figures": False}}
    run = run_scenario(scenario_from_mapping(doc))
    rec = run.result.records
    w = (rec["time"] >= 5.0) & (rec["time"] < 5.6)
    q2 = rec["plant.q[2]"][w]
    u2 = rec["controller.u[2]"][w]
    assert w.sum() == 600  # the walk got past 5.6 s
    assert q2.max() < 0.79, q2.max()
    assert np.mean(np.abs(u2) >= 199.9) < 0.35, np.mean(np.abs(u2) >= 199.9)


@pytest.mark.parametrize("kind", ("tde-ipid", "tde-ipidesmc"))
def test_the_short_wearers_walk_keeps_every_joint_off_its_stop(kind: str,
                                                               q0_perturbation: float) -> None:
    """The 50 kg x 1.55 m wearer (the envelope's light wearer, no payload) on harmonic
    drives: the reference keeps every joint at least SWING_ANKLE_MARGIN (0.015 rad) inside
    its limits, and no joint touches a stop. Before the trailing swing foot pitched toe-down
    (controller.gait.planner.trailing_pitch) the closing half step asked the right ankle
    for 0.834 rad (stop 0.8) and TDE-iPIDESMC's walk rested on the stop for 0.147 s (no law
    was a clean_walk in that cell). Measured since, over the start as planned and moved by
    ±1e-12, 3e-12 rad under the Haswell and SkylakeX kernels, at 0 and 20 kg: no time on a
    stop and no extra touchdown in all 32 walks of the two TDE laws; TDE-iPID a clean_walk in
    all 16, TDE-iPIDESMC in 12 (SkylakeX at 20 kg: one 0.030 s lift each)."""
    s = _walk(kind, q0_perturbation=q0_perturbation,
              parameters={"body_mass": 50.0, "body_height": 1.55})
    seen = {k: s[k] for k in ("joint_limit_time_s", "unplanned_lifts", "unplanned_lift_max_s",
                              "extra_touchdowns", "landing_error_max_m")}
    assert s["walk_success"] is True, seen
    assert min(s["reference_margin_rad"]) >= 0.015 - 1e-6
    assert s["joint_limit_time_s"] == 0.0 and s["extra_touchdowns"] == 0, seen
    assert s["unplanned_lifts"] <= 1 and s["unplanned_lift_max_s"] < 0.04, seen
    if kind == "tde-ipid":
        assert s["clean_walk"] is True, seen

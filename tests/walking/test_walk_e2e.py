"""End-to-end walking through the real plant FMU (fmpy), our master, real controllers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from controller.factory import make_config
from orchestrator.cli import main
from orchestrator.cosim.recording import read_csv
from plant_fmu.params import ExoParams
from tests.controller.unclipped import esmc_unclipped
from tests.same_text import assert_same_text

GROUND_TOL = 1e-3
"""A sole corner within this height of the flat ground [m] counts as standing on it (DART's
contacts penetrate the ground by up to 0.2 mm in the default walk)."""


def _cfg(tmp_path, fmu, body: str = "") -> str:
    path = tmp_path / "walk.toml"
    path.write_text(f'[plant]\nfmu = "{fmu}"\n{body}')
    return str(path)


def _summary(out) -> dict:
    return json.loads((out / "summary.json").read_text())


def _rpy_matrices(rpy: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations ``Rz(yaw) Ry(pitch) Rx(roll)`` of (N, 3) roll, pitch, yaw [rad]."""
    cr, cp, cy = (np.cos(rpy[:, i]) for i in range(3))
    sr, sp, sy = (np.sin(rpy[:, i]) for i in range(3))
    return np.stack([np.stack([cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr], -1),
                     np.stack([sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr], -1),
                     np.stack([-sp, cp * sr, cp * cr], -1)], axis=1)


def _zmp_margin_to_grounded_soles(rec: np.ndarray, params: ExoParams) -> np.ndarray:
    """Signed distance [m] (> 0 inside) of the recorded ZMP to the convex hull of the sole
    corners that touch the flat ground, per sample with a foot load.

    The support polygon comes from geometry alone: each sole's four bottom corners
    (``x = -l_fb … l_ff``, ``y = ±foot_width/2``, ``z = -l_fh`` in the foot frame) placed by
    the recorded ankle position and foot roll, pitch, yaw; a corner counts when it is within
    :data:`GROUND_TOL` of ``z = 0``. Neither the contact flags nor the contact points the ZMP
    is computed from enter it. Fewer than three grounded corners count as outside (-inf).
    """
    from scipy.spatial import ConvexHull, QhullError

    corners = np.array([[x, y, -params.l_fh] for x in (-params.l_fb, params.l_ff)
                        for y in (-0.5 * params.foot_width, 0.5 * params.foot_width)])
    soles = []
    for side in ("right", "left"):
        ankle = np.column_stack([rec[f"plant.ankle_{side}[{i}]"] for i in (1, 2, 3)])
        rpy = np.column_stack([rec[f"plant.foot_rpy_{side}[{i}]"] for i in (1, 2, 3)])
        soles.append(ankle[:, None, :] + np.einsum("nij,cj->nci", _rpy_matrices(rpy),
                                                   corners))
    pts = np.concatenate(soles, axis=1)  # (N, 8, 3) [m]
    zmp = np.column_stack([rec["plant.zmp[1]"], rec["plant.zmp[2]"]])
    loaded = np.flatnonzero(rec["plant.F_z_right"] + rec["plant.F_z_left"] > 0.0)
    margin = np.full(loaded.size, -np.inf)
    for j, k in enumerate(loaded):
        xy = pts[k, pts[k, :, 2] <= GROUND_TOL, :2]
        if len(xy) < 3:
            continue
        try:
            eq = ConvexHull(xy).equations  # rows (a, b, c): a x + b y + c <= 0 inside
        except QhullError:  # collinear corners: a line contact, no area
            continue
        margin[j] = -float(np.max(eq[:, :2] @ zmp[k] + eq[:, 2]))
    return margin


def _assert_walk_figures(out) -> None:
    """The walk's figures and its GIF (under 2 MB) were written, none of them empty."""
    for name in ("walk.gif", "walk_tracking.png", "walk_torque.png", "walk_zmp.png",
                 "walk_com.png"):
        assert (out / name).stat().st_size > 1000
    assert (out / "walk.gif").stat().st_size < 2_000_000


@pytest.mark.slow
def test_default_run_walks_the_whole_flat_plan(plant_fmu_path, tmp_path, q0_perturbation):
    """`exocosim run` without options: flat, floating base, TDE-iPIDESMC, h = 1 ms, on the
    default harmonic-drive joints (friction, 1 ms delay, torque lag, encoders, IMU and load
    cell noise) with that preset's packaged gains. Start gait + 10 steps + stop, 12 swings
    measured as touchdowns from the (exact) foot forces, the pelvis travelling the planned
    distance within 10 %, landings within 16 mm of the planned footprints, no fall, the
    exact ZMP inside the support polygon for >= 98.5 % of the samples and inside the soles
    on the ground (from the recorded foot poses) for >= 94 % with no sample 2 mm outside,
    the CoM estimate (measured q + the IMU attitude filtered with its rate, nominal model)
    within 2 cm of DART's CoM, and
    the recorded torque the law's Eq. (38) command (recomputed from the recorded measured
    signals with the preset's gains and nominal armature) clipped to the limits. Measured
    over the start as planned and moved by +-1e-12, 3e-12 rad: 3.294-3.299 of 3.30 m,
    landings 5.9-8.2 mm, CoP inside 99.1-99.5 %, soles 93.7-96.2 % (worst -0.1 mm; 95.1-95.8 %
    before the start and stop kept both feet loaded in double support), CoM
    estimate 7.8-9.9 mm (before the attitude filter: landings 26-54 mm, CoM estimate
    38-50 mm); no extra touchdown and at most one unplanned stance-foot lift, shorter than
    0.05 s: a clean_walk in 7 of 8 variants (these four starts under the Haswell and the
    SkylakeX kernels), the eighth with one 0.031 s lift just after a touchdown. Before the
    start and stop gait kept both feet loaded in double support (GaitPlan.min_ds_margin)
    2-3 lifts of up to 0.032-0.085 s in every start, from the start's push toward the first
    swing foot. The measured signals are noisy, so unlike on ideal joints the law
    leans on its clip: at some joint in 55 % of the samples, the hip pitches (joints 4,
    7) 36-39 %, before the clip up to 2.3-2.7x the limit (docs/plant.md). Figures and GIF
    for the nominal walk only."""
    from controller.tuning import preset_tuning
    from plant_fmu.actuators import PRESETS
    out = tmp_path / "out"
    nominal = q0_perturbation == 0.0
    cfg = _cfg(tmp_path, plant_fmu_path, f"q0_perturbation = {q0_perturbation!r}\n")
    assert main(["run", "--config", cfg, "--out", str(out),
                 "--animate" if nominal else "--no-figures"]) == 0
    s = _summary(out)
    assert s["actuators"] == "harmonic-drive"
    assert s["controller"] == "tde-ipidesmc" and s["comm_step_s"] == 1e-3
    assert s["status"] == "completed" and s["fallen"] is False
    assert s["steps_completed"] == s["steps_planned"] == 12  # measured touchdowns
    assert s["walk_success"] is True
    assert abs(s["distance_walked_m"] - s["planned_distance_m"]) <= 0.1 * s["planned_distance_m"]
    assert s["landing_error_max_m"] < 0.016
    assert s["cop_in_support_fraction"] >= 0.985
    assert s["com_estimate_max_error_m"] < 0.02
    assert s["extra_touchdowns"] == 0 and s["unplanned_lifts"] <= 1
    assert s["unplanned_lift_max_s"] < 0.05
    rec = read_csv(out / "results.csv")
    params = ExoParams()
    exact = rec.copy()  # the geometry check on what the body did: the exact ZMP and loads
    for name, twin in (("zmp[1]", "zmp_true[1]"), ("zmp[2]", "zmp_true[2]"),
                       ("F_z_right", "F_z_right_true"), ("F_z_left", "F_z_left_true")):
        exact[f"plant.{name}"] = rec[f"plant.{twin}"]
    margin = _zmp_margin_to_grounded_soles(exact, params)
    assert np.mean(margin >= 0.0) >= 0.93 and margin.min() > -0.002
    tau_max = np.asarray(params.tau_max)
    nominal_model = ExoParams(armature=PRESETS["harmonic-drive"]["armature"])
    law = make_config("tde-ipidesmc", dt=1e-3, params=nominal_model,
                      tuning=preset_tuning("harmonic-drive"))
    u_unclipped, u = esmc_unclipped(rec, law, "stabilizer")
    assert np.allclose(u, np.clip(u_unclipped, -tau_max, tau_max), rtol=0.0, atol=1e-9)
    if nominal:
        _assert_walk_figures(out)


@pytest.mark.slow
def test_ideal_run_walks_the_whole_flat_plan(plant_fmu_path, tmp_path, q0_perturbation):
    """`exocosim run --actuators ideal` (the paper's exact joints; flat, floating base,
    TDE-iPIDESMC, h = 1 ms): start
    gait + 10 steps + stop, 12 swings measured as touchdowns from the foot forces, the
    pelvis travelling the planned distance within 10 %, landings within 8 cm of the
    planned footprints, without falling, measured ZMP inside the measured
    support polygon for ≥ 99 % of the samples, and inside the soles on the ground (from the
    recorded foot poses, not the contacts) for ≥ 99.8 % with no sample 2 mm outside; the
    law's command before its clip (Eq. 38 recomputed from the recorded signals) below 90 %
    of every joint's limit, and the recorded torque that command clipped; the CoM estimate
    (q + pelvis attitude, nominal model) within 1 cm of DART's CoM; GIF and figures written.
    All of it on the nominal walk and with the start perturbed by ~1e-12 rad (figures and
    GIF for the nominal walk only)."""
    out = tmp_path / "out"
    nominal = q0_perturbation == 0.0
    cfg = _cfg(tmp_path, plant_fmu_path, f'actuators = "ideal"\nq0_perturbation = {q0_perturbation!r}\n')
    assert main(["run", "--config", cfg, "--out", str(out),
                 "--animate" if nominal else "--no-figures"]) == 0
    s = _summary(out)
    assert s["controller"] == "tde-ipidesmc" and s["comm_step_s"] == 1e-3
    assert s["status"] == "completed" and s["fallen"] is False
    assert s["steps_completed"] == s["steps_planned"] == 12  # measured touchdowns
    assert s["walk_success"] is True
    assert abs(s["distance_walked_m"] - s["planned_distance_m"]) <= 0.1 * s["planned_distance_m"]
    assert s["landing_error_max_m"] < 0.08 and s["zmp_error_rms_m"] < 0.10
    assert s["cop_in_support_fraction"] >= 0.99
    assert s["com_estimate_max_error_m"] < 0.01
    rec = read_csv(out / "results.csv")
    params = ExoParams()
    # measured (OpenBLAS Haswell and SkylakeX kernels): 99.95 % and 100 % of the loaded
    # samples inside, worst -0.14 mm (a foot rolling over its sole edge)
    margin = _zmp_margin_to_grounded_soles(rec, params)
    assert np.mean(margin >= 0.0) >= 0.998 and margin.min() > -0.002
    tau_max = np.asarray(params.tau_max)
    u_unclipped, u = esmc_unclipped(rec, make_config("tde-ipidesmc", dt=1e-3), "stabilizer")
    assert np.allclose(u, np.clip(u_unclipped, -tau_max, tau_max), rtol=0.0, atol=1e-9)
    # measured peak |u| / tau_max before the clip: 0.75 (hip pitch 7, Haswell), 0.73
    # (SkylakeX): the walk never leans on the saturation
    assert np.max(np.abs(u_unclipped) / tau_max) < 0.9
    if nominal:
        _assert_walk_figures(out)


@pytest.mark.slow
def test_default_controller_climbs_four_stairs(plant_fmu_path, tmp_path, q0_perturbation):
    """`--terrain stairs` (4 stairs of 0.10 m): both feet reach the fourth tread and the run
    completes without a fall; nominal and with the start perturbed by ~1e-12 rad."""
    out = tmp_path / "out"
    cfg = _cfg(tmp_path, plant_fmu_path, f"q0_perturbation = {q0_perturbation!r}\n")
    assert main(["run", "--config", cfg, "--terrain", "stairs",
                 "--out", str(out), "--no-figures"]) == 0
    s = _summary(out)
    assert s["status"] == "completed" and s["fallen"] is False
    assert s["stairs_climbed"] >= 4


def test_walking_run_is_byte_identical_twice(plant_fmu_path, tmp_path):
    """1.5 s of the default walking scenario (stabiliser in the loop, floating base) run
    twice gives byte-identical results.csv."""
    cfg = _cfg(tmp_path, plant_fmu_path, "[master]\nstop_time = 1.5\n[output]\nfigures = false\n")
    data = []
    for name in ("a", "b"):
        assert main(["run", "--config", cfg, "--out", str(tmp_path / name)]) == 0
        data.append((tmp_path / name / "results.csv").read_bytes())
    assert len(data[0]) > 100_000
    assert_same_text(data[0], data[1], "results.csv of the two runs")
    rec = read_csv(tmp_path / "a" / "results.csv")
    assert "stabilizer.zmp_target[1]" in (rec.dtype.names or ())


def test_stabilizer_can_be_switched_off(plant_fmu_path, tmp_path):
    """`[stabilizer] enabled = false` leaves the standard system (no stabiliser block), so
    the planner's q_ref reaches the controller unchanged."""
    cfg = _cfg(tmp_path, plant_fmu_path, "[stabilizer]\nenabled = false\n[master]\n"
                                         "stop_time = 0.2\n[output]\nfigures = false\n")
    assert main(["run", "--config", cfg, "--out", str(tmp_path / "o")]) == 0
    rec = read_csv(tmp_path / "o" / "results.csv")
    assert not any(n.startswith("stabilizer.") for n in rec.dtype.names or ())


def test_fixed_base_walking_reference_takes_no_step(plant_fmu_path, tmp_path):
    """The pelvis held in the air while the legs track a walking plan: no foot ever carries
    load, so 0 touchdowns, 0 distance and no walk_success (the plan alone would say 6)."""
    path = tmp_path / "fixed.toml"
    path.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nbase = "fixed"\n[gait]\nsteps = 4\n'
                    '[output]\nfigures = false\n')
    assert main(["run", "--config", str(path), "--out", str(tmp_path / "o")]) == 0
    s = _summary(tmp_path / "o")
    assert s["steps_planned"] == 6 and s["steps_completed"] == 0
    assert s["distance_walked_m"] == 0.0 and s["walk_success"] is False


@pytest.mark.slow
def test_stepping_in_place_is_steps_without_distance(plant_fmu_path, tmp_path,
                                                    q0_perturbation):
    """A plan with step length D_s = 0: every swing is measured as a touchdown, yet the
    pelvis travels less than 3 cm; nominal and with the start perturbed by ~1e-12 rad."""
    cfg = _cfg(tmp_path, plant_fmu_path, f"q0_perturbation = {q0_perturbation!r}\n"
                                         "[gait]\nD_s = 0.0\nsteps = 4\n"
                                         "[output]\nfigures = false\n")
    assert main(["run", "--config", cfg, "--out", str(tmp_path / "o")]) == 0
    s = _summary(tmp_path / "o")
    assert s["fallen"] is False and s["planned_distance_m"] == 0.0
    assert s["steps_completed"] == s["steps_planned"] == 6
    assert abs(s["distance_walked_m"]) < 0.03

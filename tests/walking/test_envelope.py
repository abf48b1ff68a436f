"""The walk beside its nominal operating point: payload, sample period, wearer (issue 12), on
the paper's ideal joints (``actuators = "ideal"``, where these figures were measured)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from controller.gait.config import GaitConfig
from controller.gait.planner import body_scaled, plan_gait, static_knee_torque
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import Stabilizer
from orchestrator.cli import main
from orchestrator.cosim.recording import read_csv
from plant_fmu.model import build_model
from plant_fmu.params import ExoParams


def _touchdowns(rec: np.ndarray, side: str, t_off: float = 0.2) -> int:
    """Touchdowns measured from the plant's contact flag: loaded after >= t_off unloaded."""
    t, c = rec["time"], rec[f"plant.contact_{side}"] > 0.5
    n, off_since = 0, None
    for k in range(1, t.size):
        if c[k - 1] and not c[k]:
            off_since = t[k]
        elif c[k] and not c[k - 1] and off_since is not None and t[k] - off_since >= t_off:
            n += 1
    return n


def _walk(tmp_path, fmu, body: str, args: list[str], dq0: float = 0.0
          ) -> tuple[dict, np.ndarray]:
    """Run ``body`` (the rest of the ``[plant]`` table, then other tables) with the start
    perturbed by ``dq0`` [rad]; the summary and the recorded results."""
    cfg = tmp_path / "walk.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nactuators = "ideal"\nq0_perturbation = {dq0!r}\n{body}')
    out = tmp_path / "out"
    code = main(["run", "--config", str(cfg), "--out", str(out), "--no-figures", *args])
    summary = json.loads((out / "summary.json").read_text())
    assert code == 0, summary.get("reason")
    return summary, read_csv(out / "results.csv")


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["tde-ipid", "tde-ipidesmc"])
def test_walks_four_steps_with_20_kg_on_the_pelvis(plant_fmu_path, tmp_path, controller,
                                                    q0_perturbation):
    """With 20 kg on the pelvis (the nominal model knows it) the 4-step flat plan (start +
    4 + stop = 6 swings) is walked through the FMU without a fall: 6 touchdowns counted
    from the plant's foot contacts and the pelvis 1.5 m further (the feet end side by side
    at (steps + 1) D_s = 5 x 0.3 m); nominal and with the start perturbed by ~1e-12 rad."""
    body = ('parameters = { payload_mass = 20.0 }\n[gait]\nsteps = 4\n'
            f'[controller]\ntype = "{controller}"\n')
    s, rec = _walk(tmp_path, plant_fmu_path, body, [], q0_perturbation)
    assert s["status"] == "completed" and s["fallen"] is False
    assert _touchdowns(rec, "right") + _touchdowns(rec, "left") == 6
    assert rec["plant.pelvis_pos[1]"][-1] - rec["plant.pelvis_pos[1]"][0] == pytest.approx(
        1.5, abs=0.05)


@pytest.mark.slow
def test_walks_four_steps_at_a_2_ms_communication_step(plant_fmu_path, tmp_path,
                                                       q0_perturbation):
    """At h = 2 ms (gains derived from the step) TDE-iPIDESMC walks the 4-step flat plan
    without a fall: 6 touchdowns from the plant's foot contacts; nominal and with the start
    perturbed by ~1e-12 rad."""
    s, rec = _walk(tmp_path, plant_fmu_path, "[gait]\nsteps = 4\n", ["--step", "0.002"],
                   q0_perturbation)
    assert s["status"] == "completed" and s["comm_step_s"] == 0.002
    assert _touchdowns(rec, "right") + _touchdowns(rec, "left") == 6


def test_dcm_gains_make_the_lipm_dcm_error_decay_at_the_chosen_rate():
    """Default K1, K2 are Englsberger's DCM law: K1 = 1 + k/omega, K2 = K1/omega with
    omega = sqrt(g/z_c); on a linear inverted pendulum c'' = omega^2 (c - p) with p = p_ref +
    K1 e + K2 e' an initial DCM error decays as exp(-k t) (Euler, 1 ms, 1 s)."""
    params = ExoParams()
    plan = plan_gait(GaitConfig(steps=1), params)
    cfg = StabilizerConfig()
    stab = Stabilizer(walking_reference(plan, params, cfg), params, cfg, 1e-3)
    w, k = stab.omega, cfg.dcm_gain
    assert 3.0 < w < 3.7  # sqrt(9.81 / z_c) for a CoM 0.7-1.1 m above the soles
    assert stab.K1 == pytest.approx(1.0 + k / w) and stab.K2 == pytest.approx(stab.K1 / w)
    e, de, dt = 0.01, 0.0, 1e-4  # CoM error [m], its rate [m/s]
    for _ in range(10000):
        dde = w * w * (e - (stab.K1 * e + stab.K2 * de))
        e, de = e + dt * de, de + dt * dde
    assert e + de / w == pytest.approx(0.01 * math.exp(-k * 1.0), rel=0.02)


def test_static_knee_torque_matches_the_two_link_lever():
    """For a stance leg with equal thigh and shank l the knee sits sqrt(l^2 - d^2/4) off the
    hip-ankle line, so the static knee torque is (m_above_knee g) times that lever."""
    p = ExoParams()
    segs = {s.name: s for s in p.segments()}
    m = sum(s.mass for s in p.segments()) - segs["right_shank"].mass - segs["right_foot"].mass
    ell = 0.5 * (p.l_2 + p.l_3)
    d = 0.76
    lever = math.sqrt(ell * ell - d * d / 4.0)
    assert static_knee_torque(p, d) == pytest.approx(m * 9.81 * lever, rel=2e-3)


def _dart_stance_knee_moment(params: ExoParams, config: GaitConfig) -> float:
    """Static right-knee torque [N·m] in the plan's mid right stance, from the plant's DART
    model: the moment about the knee axis of the weight of every body above the knee.

    The sample is the right-stance sample whose pelvis is nearest above the right ankle
    (x); DART's bodies are put at its joint angles (level pelvis). In static single support
    the bodies above the stance knee carry only gravity and the knee's reaction, so the
    knee holds ``Σ (c_b - p_knee) × m_b g`` about its axis, whatever the ground force.
    """
    plan = plan_gait(config, params)
    ss = np.flatnonzero(plan.phase == 1)
    k = ss[np.argmin(np.abs(plan.hip[ss, 0] - plan.ankle_right[ss, 0]))]
    model = build_model(params, base="fixed")
    skel = model.skeleton
    pos = skel.getPositions()
    pos[model.dof_index] = plan.q[k]
    skel.setPositions(pos)
    T = skel.getBodyNode("right_shank").getTransform().matrix()  # knee frame [m]
    axis = T[:3, :3] @ np.asarray(skel.getJoint("joint_3").getAxis())
    g = np.asarray(model.world.getGravity())
    below = {"right_shank", "right_ankle_link", "right_foot"}
    bodies = [skel.getBodyNode(i) for i in range(skel.getNumBodyNodes())]
    return abs(float(sum(axis @ np.cross(np.asarray(b.getCOM()) - T[:3, 3], b.getMass() * g)
                         for b in bodies if b.getName() not in below)))


def test_hip_height_follows_the_wearer_and_the_load():
    """The default wearer keeps z_h; a 50 kg / 1.55 m wearer keeps the default knee bend
    ((z_h - l_fh)/(l_2 + l_3)) and is plannable (it was not at z_h = 0.83); a 100 kg / 1.90 m
    wearer with 20 kg gets a straighter knee whose static mid-stance knee torque in the
    plant's DART model is below 80 % of the limit (measured 188 N·m = 75 %), where the
    knee bend of the leg-length rule alone needs over 90 % (measured 241 N·m = 96 %), and
    DART's torque is 85-92 % of the planner's lever model (measured 88.5 %)."""
    g = GaitConfig()
    ref = ExoParams()
    assert body_scaled(g, ref) is g
    small = ExoParams(body_mass=50.0, body_height=1.55)
    z = body_scaled(g, small).z_h
    assert (z - small.l_fh) / (small.l_2 + small.l_3) == pytest.approx(
        (g.z_h - ref.l_fh) / (ref.l_2 + ref.l_3))
    assert plan_gait(GaitConfig(steps=1), small).n_steps == 3
    big = ExoParams(body_mass=100.0, body_height=1.90, payload_mass=20.0)
    z = body_scaled(g, big).z_h
    z_legs = big.l_fh + (g.z_h - ref.l_fh) * (big.l_2 + big.l_3) / (ref.l_2 + ref.l_3)
    assert z > z_legs  # the load rule straightened the knee
    tau_knee = big.tau_max[2]  # [N·m]
    dart = _dart_stance_knee_moment(big, g)
    assert dart < 0.80 * tau_knee
    # the planner's lever model (thigh, trunk and swing leg on the hip-ankle line) is
    # conservative: its 212.5 N·m (the 85 % target) is 13 % above DART's
    assert 0.85 < dart / static_knee_torque(big, z - big.l_fh) < 0.92
    assert _dart_stance_knee_moment(big, g.replace(scale_to_body=False, z_h=z_legs)) \
        > 0.90 * tau_knee


@pytest.mark.slow
def test_climbs_four_stairs_of_0_15_m(plant_fmu_path, tmp_path, q0_perturbation):
    """Building-stair rise 0.15 m (run 0.30 m), TDE-iPIDESMC: all 4 stairs climbed (highest
    tread a foot stood on in contact, from the plant's ankle height) without a fall; nominal
    and with the start perturbed by ~1e-12 rad."""
    body = 'terrain = "stairs"\n[gait]\nstair_rise = 0.15\n'
    s, _ = _walk(tmp_path, plant_fmu_path, body, [], q0_perturbation)
    assert s["status"] == "completed" and s["stairs_climbed"] == 4

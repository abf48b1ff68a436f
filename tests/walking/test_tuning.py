"""The one default exoskeleton tuning: coupled TDE stability against DART's mass matrix,
one procedure for all three laws, and a fixed-base CSV-reference run that does not chatter."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from controller.factory import KINDS, make_config
from controller.nominal import alpha_from_model, min_joint_inertia
from controller.tuning import load_tuning
from plant_fmu.params import ExoParams
from plant_fmu.plant import ExoPlant

MBAR = np.asarray(load_tuning()["exoskeleton"]["Mbar"])


def _dart_samples(n: int, seed: int, base: str) -> list[np.ndarray]:
    """Joint block of DART's inverse mass matrix at ``n`` random postures in the limits."""
    plant = ExoPlant(base=base)
    s = plant._skel  # test-only access to DART's mass matrix
    idx = plant.model.dof_index
    par = plant.params
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        pos = s.getPositions()
        pos[idx] = rng.uniform(par.q_min, par.q_max)
        s.setPositions(pos)
        out.append(np.linalg.inv(s.getMassMatrix())[np.ix_(idx, idx)])
    return out


def _kappa(mbar: np.ndarray, samples: list[np.ndarray]) -> float:
    r = np.sqrt(mbar)
    return max(float(np.linalg.eigvalsh(r[:, None] * m * r[None, :])[-1]) for m in samples)


@pytest.fixture(scope="module")
def floating() -> list[np.ndarray]:
    return _dart_samples(1000, 123, "floating")


def test_default_mbar_meets_the_coupled_condition_on_dart(floating):
    """On postures not used to size it, κ = max eig(Mbar·M⁻¹) of the default Mbar is < 1.1
    floating and fixed (sized to 1, bound 2); the per-joint rule α = 3/(2 m_eff) alone
    exceeds the bound 2 on the floating base (2.1)."""
    cfg = make_config("tde-ipid", dt=1e-3)
    np.testing.assert_allclose(1.0 / np.asarray(cfg.alpha), MBAR, rtol=1e-12)
    assert _kappa(MBAR, floating) < 1.1
    assert _kappa(MBAR, _dart_samples(60, 7, "fixed")) < 1.1
    per_joint_rule = 1.0 / alpha_from_model(ExoParams(), margin=3.0)
    assert _kappa(per_joint_rule, floating) > 2.0


def test_default_mbar_is_the_documented_rule(floating):
    """Mbar = s·m_eff with m_eff = min_q 1/(M⁻¹)_ii of DART's floating-base model and one
    factor s (within 15 %: m_eff is a minimum over other random postures than the sizing's,
    the hip pitch minimum sits near the limits and varies most), and κ(m_eff) ≈ 1/s: scaling m_eff to κ = 1."""
    m_eff = 1.0 / np.max([np.diag(m) for m in floating], axis=0)
    s = MBAR / m_eff
    assert np.ptp(s) / np.mean(s) < 0.15
    assert _kappa(m_eff, floating) * np.mean(s) == pytest.approx(1.0, abs=0.1)


def test_per_joint_condition_holds_as_the_necessary_check():
    """α > 1/(2 min M_ii) on every joint (Mbar < 2 min M_ii, here by a factor > 4)."""
    assert np.all(2.0 * min_joint_inertia(ExoParams()) / MBAR > 4.0)


@pytest.mark.parametrize("kind", KINDS)
def test_common_is_one_procedure_for_all_three_laws(kind):
    """tuning = "common" (the procedure without the packaged per-law tables), every law:
    α = 1/Mbar (PID: torque gains Mbar × the model-free laws' gains); the error polynomial
    has roots -λ, -μ, -λᵢ = -200, -10, -2 rad/s; ESMC layer poles μ, λ."""
    cfg = make_config(kind, dt=1e-3, tuning="common")
    ref = make_config("tde-ipid", dt=1e-3, tuning="common")
    scale = MBAR if kind == "pid" else np.ones(10)
    for key in ("Kp", "Ki", "Kd"):
        np.testing.assert_allclose(getattr(cfg, key), scale * np.asarray(getattr(ref, key)))
    roots = np.sort(np.roots([1.0, ref.Kd[0], ref.Kp[0], ref.Ki[0]]).real)
    np.testing.assert_allclose(roots, [-200.0, -10.0, -2.0], rtol=1e-9)
    if kind == "tde-ipidesmc":
        np.testing.assert_allclose(cfg.c, 10.0)
        np.testing.assert_allclose((np.asarray(cfg.E) + cfg.eta) / np.asarray(cfg.delta), 200.0)


def test_scenario_overrides_still_apply_and_margin_scales_mbar():
    """[controller] values replace the procedure's; alpha_margin m scales Mbar by 2/m."""
    cfg = make_config("tde-ipidesmc", dt=1e-3, overrides={"E": 50.0, "Kd": 300.0},
                      tuning="common")
    assert cfg.E == (50.0,) * 10 and cfg.Kd == (300.0,) * 10
    np.testing.assert_allclose(cfg.delta, 60.0 / 200.0)
    cfg = make_config("tde-ipid", dt=1e-3, overrides={"alpha_margin": 4.0})
    np.testing.assert_allclose(1.0 / np.asarray(cfg.alpha), MBAR / 2.0)


def _h_inf(cfg) -> float:
    """‖p/(p³ + Kd p² + Kp p + Ki)‖∞ [s²]: error per unit TDE residual (dense ω grid)."""
    w = np.logspace(-2, 4, 4000)
    p = 1j * w
    return float(np.max(np.abs(p / (p ** 3 + cfg.Kd[0] * p ** 2 + cfg.Kp[0] * p + cfg.Ki[0]))))


def test_fixed_base_csv_reference_tracks_without_chatter(plant_fmu_path, tmp_path):
    """Fixed base, smooth CSV reference, the common procedure's TDE-iPID, 2 s on the real FMU
    (tuning = "common": the bound is that of its one designed polynomial): no torque
    ever at its limit, and RMS error per joint < ‖H‖∞·D with H the designed error dynamics
    from a TDE residual and D = 2 rad/s², the reference's own peak acceleration (TDE must
    cancel F to better than the motion it asks for), on ideal joints (the bound assumes the
    exact sensing and torque of the paper's setting). The per-joint α with a triple pole at
    100 rad/s saturates here in 18 % of the samples with 14 mrad RMS on the hip roll."""
    from orchestrator.cli import main
    from orchestrator.cosim.recording import read_csv
    par = ExoParams()
    d = np.array([0.05, 0.1, -0.4, 0.3, 0.05, -0.05, -0.3, 0.4, -0.1, -0.05])  # [rad]
    t = np.arange(201) * 0.01
    q = np.asarray(par.q0) + d * (1.0 - np.cos(np.pi * t))[:, None] / 2.0
    D = float(np.max(np.abs(d)) * np.pi ** 2 / 2.0)  # peak |q̈_ref| [rad/s²]
    assert D == pytest.approx(2.0, rel=0.03)
    rows = ["time," + ",".join(f"q[{i}]" for i in range(1, 11))]
    rows += [",".join(repr(float(v)) for v in (tt, *row)) for tt, row in zip(t, q)]
    (tmp_path / "ref.csv").write_text("\n".join(rows) + "\n")
    cfg_path = tmp_path / "s.toml"
    cfg_path.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nbase = "fixed"\n'
                        'actuators = "ideal"\n'
                        '[reference]\ncsv = "ref.csv"\n[controller]\ntype = "tde-ipid"\n'
                        'tuning = "common"\n'
                        '[master]\nstop_time = 2.0\n[output]\nfigures = false\n')
    out = tmp_path / "out"
    assert main(["run", "--config", str(cfg_path), "--out", str(out)]) == 0
    rec = read_csv(Path(out) / "results.csv")
    u = np.column_stack([rec[f"controller.u[{i}]"] for i in range(1, 11)])
    e = np.column_stack([rec[f"reference.q_ref[{i}]"] - rec[f"plant.q[{i}]"]
                         for i in range(1, 11)])
    assert len(rec) == 2001
    assert np.all(np.abs(u) < 0.5 * np.asarray(par.tau_max))
    bound = _h_inf(make_config("tde-ipid", dt=1e-3, tuning="common")) * D
    assert np.all(np.sqrt(np.mean(e ** 2, axis=0)) < bound)


def test_default_gains_meet_the_stance_routh_condition_on_the_fixed_base():
    """With J = M_jj of DART's fixed-base plant at q0, Kp/Kd < M̄_j/(J_j·dt) on every joint
    (TDE on a joint with J ≫ M̄ acts as a PID with I/P = Kp/Kd); a triple pole at
    100 rad/s (Kp/Kd = 100 1/s) violates it at the hip roll."""
    plant = ExoPlant(base="fixed")
    s = plant._skel  # test-only access to DART's mass matrix
    idx = plant.model.dof_index
    pos = s.getPositions()
    pos[idx] = plant.params.q0
    s.setPositions(pos)
    J = np.diag(s.getMassMatrix())[idx]
    cfg = make_config("tde-ipid", dt=1e-3)
    limit = MBAR / (J * 1e-3)
    assert np.all(np.asarray(cfg.Kp) / np.asarray(cfg.Kd) < limit)
    assert 3.0 * 100.0 ** 2 / (3.0 * 100.0) > limit.min()

"""`compare --tuning FILE` builds its controllers from the file; held-out sets and statistics."""

from __future__ import annotations

import math
from importlib import resources

import numpy as np
import pytest

from orchestrator.cli import main
from tests.tuning.conftest import procedure_text


def _tuned_file(tmp_path):
    text = procedure_text()
    kp = [float(100 + j) for j in range(10)]
    c = [float(5 + j) for j in range(10)]
    path = tmp_path / "tuned.toml"
    path.write_text(text + f"\n[exoskeleton.pid]\nKp = {kp}\n\n[exoskeleton.tde-ipid]\n"
                           f"Kd = {[150.0] * 10}\n\n[exoskeleton.tde-ipidesmc]\nc = {c}\n")
    return path, kp, c


def test_compare_tuning_builds_the_laws_from_the_file(plant_fmu_path, tmp_path, monkeypatch):
    """compare --tuning FILE: the controller objects make_controller builds carry the file's
    per-law gains (PID Kp, TDE-iPID Kd, ESMC c), and the rest keeps the common procedure."""
    from controller import factory
    path, kp, c = _tuned_file(tmp_path)
    built = {}
    real = factory.make_controller

    def spy(kind, **kw):
        law = real(kind, **kw)
        built[kind] = law
        return law

    from orchestrator.exo.scenario import build  # where the scenario builder looks it up
    monkeypatch.setattr(build, "make_controller", spy)
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\n')
    out = tmp_path / "cmp"
    assert main(["compare", "--config", str(cfg), "--tuning", str(path), "--stop", "0.02",
                 "--no-figures", "--out", str(out)]) == 0
    assert set(built) == {"pid", "tde-ipid", "tde-ipidesmc"}
    assert np.array_equal(built["pid"].gains[0], kp)
    assert np.array_equal(built["tde-ipid"].gains[2], [150.0] * 10)
    assert np.array_equal(built["tde-ipidesmc"]._gain("c"), c)
    common = factory.make_config("tde-ipid", dt=1e-3, tuning="common")
    assert np.array_equal(built["tde-ipid"].gains[0], common.Kp)  # not in the file: procedure
    assert f"tuning: {path}" in (out / "comparison.md").read_text()


def test_packaged_tables_are_the_defaults_and_common_drops_them(tmp_path):
    """Without a tuning file the configs are the packaged file's (its per-law tables, PID's
    and TDE-iPIDESMC's, included); tuning = "common" equals the packaged file with the
    tables cut out (the common procedure alone) and differs from the default in every
    gain of a table; TDE-iPID, without a table, is the same under both."""
    import tomllib

    from controller.factory import make_config
    from controller.tuning import TUNING_FILE
    packaged = resources.files("controller").joinpath(TUNING_FILE)
    text = packaged.read_text("utf-8")
    tables = tomllib.loads(text)["exoskeleton"]
    tuned = [k for k in ("pid", "tde-ipid", "tde-ipidesmc") if k in tables]
    assert tuned == ["pid", "tde-ipidesmc"]  # TDE-iPID keeps the procedure (docs/tuning.md)
    cut = tmp_path / "procedure.toml"
    cut.write_text(procedure_text(), encoding="utf-8")
    for kind in ("pid", "tde-ipid", "tde-ipidesmc"):
        assert make_config(kind, dt=1e-3) == make_config(kind, dt=1e-3, tuning=str(packaged))
        common = make_config(kind, dt=1e-3, tuning="common")
        assert common == make_config(kind, dt=1e-3, tuning=str(cut))
        default = make_config(kind, dt=1e-3)
        if kind not in tables:
            assert default == common
            continue
        for key in tables[kind]:
            assert list(getattr(default, key)) == tables[kind][key]
            assert getattr(common, key) != getattr(default, key), (kind, key)


def test_scenario_overrides_win_over_the_files_law_table(tmp_path):
    """A [controller] value lies above the tuning file's table: Kp = 3 replaces the file's."""
    from controller.factory import make_config
    path, kp, _ = _tuned_file(tmp_path)
    assert list(make_config("pid", dt=1e-3, tuning=path).Kp) == kp
    assert make_config("pid", dt=1e-3, tuning=path, overrides={"Kp": 3.0}).Kp == (3.0,) * 10


def test_training_and_heldout_sets_are_disjoint():
    """No held-out walk (any seed) has the conditions of a training walk, the noise seeds
    differ, and the check catches a held-out set that repeats a training case."""
    from orchestrator.exo.tuning.scenarios import (
        HELDOUT,
        HELDOUT_SEEDS,
        TRAINING,
        TRAINING_SEED,
        case_documents,
        check_disjoint,
        condition_key,
    )
    train = list(case_documents({}, TRAINING, TRAINING_SEED).values())
    held = [d for s in HELDOUT_SEEDS for d in case_documents({}, HELDOUT, s).values()]
    check_disjoint(train, held)
    assert TRAINING_SEED not in HELDOUT_SEEDS and len(HELDOUT_SEEDS) >= 5
    assert len({condition_key(d) for d in train}) == len(TRAINING) >= 4
    assert len({condition_key(d) for d in held}) == len(HELDOUT) >= 4
    with pytest.raises(ValueError, match="equals a training scenario"):
        check_disjoint(train, held + list(case_documents({}, TRAINING, 7).values())[:1])


def _row(kind, case, seed, err, ok=True):
    return {"values": {"controller.type": kind, "case": case, "disturbance.seed": seed},
            "status": "completed",
            "summary": {"rms_error_rad": [err] * 10, "peak_torque_Nm": [10.0] * 10,
                        "walk_success": ok}}


def test_heldout_statistics_and_wilcoxon_on_hand_made_rows():
    """ESMC lower than TDE-iPID in all 8 pairs: one-sided Wilcoxon p = 1/2^8 (exact),
    significant; mean ± std per joint and success rates as computed by hand."""
    from orchestrator.exo.tuning.heldout import heldout_stats, heldout_table, wilcoxon_esmc
    rows = []
    for k, (case, seed) in enumerate([(c, s) for c in ("a", "b") for s in (1, 2, 3, 4)]):
        rows.append(_row("tde-ipid", case, seed, 0.02 + 0.001 * k, ok=k % 2 == 0))
        rows.append(_row("tde-ipidesmc", case, seed, 0.01 + 0.0005 * k))
    test = wilcoxon_esmc(rows)
    assert test["pairs"] == 8 and test["esmc_lower_in"] == 8
    assert math.isclose(test["p_value"], 1.0 / 2 ** 8) and test["significant"]
    stats = heldout_stats(rows)
    ipid = np.array([0.02 + 0.001 * k for k in range(8)])
    assert np.allclose(stats["tde-ipid"]["rms_error_mean_rad"], ipid.mean())
    assert np.allclose(stats["tde-ipid"]["rms_error_std_rad"], ipid.std(ddof=1))
    assert stats["tde-ipid"]["success_rate"] == 0.5
    assert stats["tde-ipidesmc"]["success_rate"] == 1.0
    assert "significant at 0.05" in heldout_table(stats, test, "common", [1, 2, 3, 4])


def test_tune_centres_each_law_on_the_gains_the_walk_uses():
    """The search's centre (trial 0, factor 1) is the exoskeleton's, not the generic plant's:
    with --tuning common, PID Kp = Mbar·(λμ + λλ_i + μλ_i) = Mbar·2420 N·m/rad with the
    packaged poles (200, 10, 2) rad/s and TDE-iPID Kd = λ + μ + λ_i = 212 1/s; without,
    every searched gain equals the one the default walk builds its controller with (the
    packaged per-law tables)."""
    import tomllib

    from controller.factory import make_config
    from controller.tuning import TUNING_FILE
    from orchestrator.exo.tuning.setup import law_setups
    packaged = tomllib.loads(resources.files("controller").joinpath(TUNING_FILE)
                             .read_text("utf-8"))["exoskeleton"]
    laws = ["pid", "tde-ipid", "tde-ipidesmc"]
    setups = {s.kind: s for s in law_setups(laws, base={}, base_dir=".", cases=None,
                                            tuning="common", budget=4, seed=0)}
    mbar = np.asarray(packaged["Mbar"])
    assert np.allclose(setups["pid"].defaults["Kp"], mbar * 2420.0, rtol=1e-12)
    assert np.allclose(setups["pid"].defaults["Kd"], mbar * 212.0, rtol=1e-12)
    assert setups["tde-ipid"].defaults["Kd"] == [212.0] * 10
    setups = {s.kind: s for s in law_setups(laws, base={}, base_dir=".", cases=None,
                                            tuning=None, budget=4, seed=0)}
    for kind, setup in setups.items():
        walk = make_config(kind, dt=1e-3, model="exoskeleton")
        common = make_config(kind, dt=1e-3, model="exoskeleton", tuning="common")
        assert (walk != common) == (kind != "tde-ipid")  # the packaged tables: PID, ESMC
        for key, values in setup.defaults.items():
            assert values == list(getattr(walk, key)), (kind, key)


def test_compare_heldout_end_to_end_on_a_local_cluster(plant_fmu_path, tmp_path):
    """compare --heldout --tuning FILE --seeds 2 (0.3 s walks, 1 worker): 3 laws × 4 held-out
    cases × 2 seeds = 24 real walks, each carrying the file as its tuning and a held-out
    seed; the statistics count 8 walks per law, the Wilcoxon test pairs the 8 (case, seed)
    walks of the two TDE laws, and heldout.md / .json / .png are written."""
    import json
    import tomllib

    from orchestrator.exo.tuning.scenarios import HELDOUT, HELDOUT_SEEDS
    path, _, _ = _tuned_file(tmp_path)
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\n')
    out = tmp_path / "ho"
    assert main(["compare", "--config", str(cfg), "--tuning", str(path), "--heldout",
                 "--seeds", "2", "--stop", "0.3", "--workers", "1", "--out", str(out)]) == 0
    runs = sorted((out / "heldout" / "runs").glob("*/run.toml"))
    assert len(runs) == 24
    docs = [tomllib.loads(p.read_text()) for p in runs]
    assert {d["controller"]["tuning"] for d in docs} == {str(path)}
    assert {d["disturbance"]["seed"] for d in docs} == set(HELDOUT_SEEDS[:2])
    data = json.loads((out / "heldout.json").read_text())
    assert {k: v["walks"] for k, v in data["stats"].items()} == {
        "pid": 8, "tde-ipid": 8, "tde-ipidesmc": 8}
    assert set(data["stats"]["pid"]["per_case_success"]) == set(HELDOUT)
    assert data["wilcoxon"]["pairs"] == 8
    assert "Wilcoxon signed-rank" in (out / "heldout.md").read_text()
    assert (out / "heldout.png").stat().st_size > 10_000

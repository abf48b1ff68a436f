"""The equal-effort tuning (examples/tuned.toml) against the common procedure on the held-out
scenarios (docs/tuning.md, "Measured at the landed commit"), rerun in full (3 laws × 4 cases
× 5 noise seeds, per tuning), and the whole default walk of the three laws: all on the
paper's ideal joints (``actuators = "ideal"``, where they were measured; examples/envelope.toml
sets it too)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main

LAWS = ("pid", "tde-ipid", "tde-ipidesmc")
TUNED = Path(__file__).resolve().parents[2] / "examples" / "tuned.toml"


def _heldout(tmp_path, fmu, name: str, *extra: str) -> tuple[dict, dict]:
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\nactuators = "ideal"\n')
    out = tmp_path / name
    assert main(["compare", "--config", str(cfg), "--heldout", "--workers", "2",
                 "--no-figures", "--out", str(out), *extra]) == 0
    data = json.loads((out / "heldout.json").read_text())
    walks = {}
    for run in (out / "heldout" / "runs").glob("*/run.json"):
        v = json.loads(run.read_text())["values"]
        s = json.loads((run.parent / "summary.json").read_text())
        walks[(v["controller.type"], v["case"], v["disturbance.seed"])] = s
    return data, walks


@pytest.mark.slow
def test_tuned_laws_beat_the_common_procedure_on_the_heldout_set(plant_fmu_path, tmp_path):
    """Held out, 20 walks per law and tuning, the README's claims with thresholds outside
    the spread measured over nine variants (benchmarks/bench_spread.py: OpenBLAS Haswell and
    SkylakeX, each with q0 perturbed by 0, ±1e-12 and 3e-12 rad, and SkylakeX with numba
    generic; docs/development.md). Measured (min-max over the variants): success common
    0 / 70-80 / 75-80 %, tuned 75 / 75-90 / 75-80 % (PID / TDE-iPID / TDE-iPIDESMC); tuned
    mean RMS e1…e10 lower than common's in 20 / 17-20 / 15-18 of the 20 paired walks;
    TDE-iPIDESMC below TDE-iPID in 16-20 (common) and 15-19 (tuned) of 20 pairs (Wilcoxon p
    1e-6 to 0.18: not asserted). Thresholds: one walk fewer than the lowest measured."""
    common, c_walks = _heldout(tmp_path, plant_fmu_path, "common", "--tuning", "common")
    tuned, t_walks = _heldout(tmp_path, plant_fmu_path, "tuned", "--tuning", str(TUNED))
    assert common["tuning"] == "common" and tuned["tuning"] == str(TUNED)
    assert {k: v["walks"] for k, v in tuned["stats"].items()} == dict.fromkeys(LAWS, 20)
    rate = {t: {k: v["success_rate"] for k, v in d["stats"].items()}
            for t, d in (("common", common), ("tuned", tuned))}
    assert rate["common"]["pid"] == 0.0, rate  # the procedure's PID is too soft to stand
    assert rate["common"]["tde-ipid"] >= 0.65 and rate["common"]["tde-ipidesmc"] >= 0.70, rate
    assert rate["tuned"]["pid"] >= 0.70, rate
    assert rate["tuned"]["tde-ipid"] >= 0.70 and rate["tuned"]["tde-ipidesmc"] >= 0.70, rate
    for law, least in (("pid", 19), ("tde-ipid", 16), ("tde-ipidesmc", 14)):
        keys = sorted(k for k in t_walks if k[0] == law)
        assert len(keys) == 20 and set(keys) == {k for k in c_walks if k[0] == law}
        lower = sum(np.mean(t_walks[k]["rms_error_rad"]) < np.mean(c_walks[k]["rms_error_rad"])
                    for k in keys)
        assert lower >= least, (law, lower)
    for d in (common, tuned):
        w = d["wilcoxon"]
        assert w["pairs"] == 20 and w["esmc_lower_in"] >= 14, w
    for case in ("payload-10kg", "push-forward", "wearer-90kg"):  # every tuned law, 5/5
        assert all(tuned["stats"][law]["per_case_success"][case] == 1.0 for law in LAWS), case

    # the paper's ordering ESMC <= iPID <= PID (README), where it holds in all nine variants:
    # under the procedure on joints 3-5 (e3 the closest: 0.82 <= 0.87 deg with SkylakeX;
    # on e1 and e2 in 7 of 9); tuned on e5 over all walks and on e3 over the three cases
    # every law walks, where tuned PID's e2 is the lowest or tied with TDE-iPID's
    def mean_e(data, walks, law, j, cases=None):
        if cases is None:
            return data["stats"][law]["rms_error_mean_rad"][j - 1]
        return float(np.mean([s["rms_error_rad"][j - 1] for k, s in walks.items()
                              if k[0] == law and k[1] in cases]))
    for j in range(3, 6):
        e = [mean_e(common, c_walks, law, j) for law in reversed(LAWS)]
        assert e[0] <= e[1] <= e[2], (j, e)
    e = [mean_e(tuned, t_walks, law, 5) for law in reversed(LAWS)]
    assert e[0] <= e[1] <= e[2], e
    walked = ("payload-10kg", "push-forward", "wearer-90kg")
    e = [mean_e(tuned, t_walks, law, 3, walked) for law in reversed(LAWS)]
    assert e[0] <= e[1] <= e[2], e
    # ankle pitch: tuned PID the lowest in all nine variants before the start and stop kept
    # both feet loaded in double support; since then (nominal variant) PID 0.515 deg,
    # TDE-iPID 0.514 deg (a tie within 0.2 %), TDE-iPIDESMC 0.551 deg
    e2 = {law: mean_e(tuned, t_walks, law, 2, walked) for law in LAWS}
    assert e2["pid"] < e2["tde-ipidesmc"] and e2["pid"] <= 1.03 * e2["tde-ipid"], e2


@pytest.mark.slow
def test_every_tuned_law_walks_the_whole_default_walk(plant_fmu_path, tmp_path,
                                                      q0_perturbation):
    """exocosim compare with the packaged defaults (tuned PID and TDE-iPIDESMC, the
    procedure's TDE-iPID), nominal and with the start perturbed by ~1e-12 rad: each law
    lands all 12 swings of the flat default walk (walk_success), so the comparison covers
    the whole walk for all three (under the common procedure PID fell at 2.0 s);
    TDE-iPIDESMC's RMS error < TDE-iPID's against the plan on joints 1, 3, 4, 5 (measured
    ratio ≤ 0.85, at e1) and against what each tracked on joints 1, 2, 4, 5 (≤ 0.39), and
    ≤ 0.7× TDE-iPID's summed over joints 1-5 against the plan (0.46-0.56). At the ankle
    pitch against the plan (ratio 0.82-1.02) and the knee tracked (0.64-1.06) the two are
    within the spread of nine variants (benchmarks/bench_spread.py), so not ordered.
    Landing error RMS: TDE-iPIDESMC ≤ 10 mm (measured 7.4-9.1), PID ≤ 20 mm (16.5-17.4)."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\nactuators = "ideal"\n'
                   f'q0_perturbation = {q0_perturbation!r}\n')
    out = tmp_path / "cmp"
    assert main(["compare", "--config", str(cfg), "--no-figures", "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    for law in LAWS:
        s = data[law]
        assert s["walk_success"] is True, (law, s["fall_time_s"])
        assert s["steps_completed"] == s["steps_planned"] == 12, law
        assert s["sim_time_s"] >= 12.0, law
    # docs/walking.md, "Measured"
    for key, joints in (("rms_error_rad", [0, 2, 3, 4]), ("tracking_rms_error_rad", [0, 1, 3, 4])):
        esmc = np.asarray(data["tde-ipidesmc"][key])[joints]
        assert np.all(esmc < np.asarray(data["tde-ipid"][key])[joints]), key
    esmc, ipid = (np.sum(data[law]["rms_error_rad"][:5]) for law in ("tde-ipidesmc", "tde-ipid"))
    assert esmc <= 0.7 * ipid, (esmc, ipid)
    assert data["tde-ipidesmc"]["landing_error_rms_m"] <= 0.010
    assert data["pid"]["landing_error_rms_m"] <= 0.020


@pytest.mark.slow
def test_the_whole_envelope_with_the_packaged_defaults(plant_fmu_path, tmp_path):
    """exocosim sweep examples/envelope.toml (192 walks, 2 workers), the README's envelope
    claim. Measured over nine variants (benchmarks/bench_spread.py): walk_success in 60 /
    55-57 / 57-58 of 64 cells (TDE-iPIDESMC / TDE-iPID / PID; since the stairs-down heel-off
    63 / 56 / 58 in the nominal variant, the same since the start and stop keep both feet
    loaded), mean RMS error over the
    envelope 0.50 / 0.89-0.93 / 0.87-0.97 deg: TDE-iPIDESMC's is the lowest by far in every
    variant, TDE-iPID's and PID's swap within the spread (not ordered). Thresholds: one cell
    fewer than the lowest measured; ESMC's error ≤ 0.65× either other law's (0.50/0.87 =
    0.57 the closest) and ≤ 0.55 deg."""
    import csv
    import math
    root = Path(__file__).resolve().parents[2]
    spec = tmp_path / "envelope.toml"
    text = (root / "examples" / "envelope.toml").read_text()
    assert "\n[set]\n" in text
    spec.write_text(text.replace("\n[set]\n", f'\n[set]\n"plant.fmu" = "{plant_fmu_path}"\n', 1))
    out = tmp_path / "env"
    assert main(["sweep", str(spec), "--workers", "2", "--out", str(out)]) == 0
    with open(out / "sweep.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 192
    ok = {law: sum(r["walk_success"] == "true" for r in rows if r["controller.type"] == law)
          for law in LAWS}
    assert ok["tde-ipidesmc"] >= 59 and ok["tde-ipid"] >= 54 and ok["pid"] >= 56, ok
    # the README's limit, 9 of 9 variants: TDE-iPID and PID fall at a 4 ms step. (Stairs
    # down: since the heel-off TDE-iPIDESMC walks 3 of its 4 cells in the nominal variant,
    # but the 0.10 m cell only 2 of 4 starts perturbed by 1e-12 rad: chaotic, not asserted.)
    slow = [r for r in rows if r["case"] == "communication step" and
            float(r["master.step"]) == 0.004 and r["controller.type"] != "tde-ipidesmc"]
    assert len(slow) == 4 and all(r["fallen"] == "true" for r in slow), slow
    err = {}
    for law in LAWS:
        vals = [np.mean([float(r[f"rms_error_rad[{j}]"]) for j in range(1, 11)])
                for r in rows if r["controller.type"] == law and r["rms_error_rad[1]"]]
        err[law] = math.degrees(float(np.mean(vals)))
    assert err["tde-ipidesmc"] <= 0.65 * min(err["tde-ipid"], err["pid"]), err
    assert err["tde-ipidesmc"] <= 0.55, err
    # clean_walk (README): on ideal joints far rarer than walk_success for the TDE laws,
    # whose walks keep one short stance-foot lift at a landing (the closing step's);
    # measured once (nominal variant, since the start and stop keep both feet loaded):
    # PID 39, TDE-iPIDESMC 7, TDE-iPID 1 of 64 cells (46 / 8 / 2 before)
    clean = {law: sum(r["clean_walk"] == "true" for r in rows if r["controller.type"] == law)
             for law in LAWS}
    assert clean["pid"] >= 33 and clean["tde-ipidesmc"] <= 20 and clean["tde-ipid"] <= 10, clean

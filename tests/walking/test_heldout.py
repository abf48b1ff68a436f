"""The equal-effort tuning (examples/tuned.toml) against the common procedure on the held-out
scenarios (docs/tuning.md, "Measured at the landed commit"), rerun in full (3 laws × 4 cases
× 5 noise seeds, per tuning), and the whole default walk of the three laws."""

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
    cfg.write_text(f'[plant]\nfmu = "{fmu}"\n')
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
    """Held out, 20 walks per law and tuning. Measured: success common 0 / 75 / 80 %, tuned
    75 / 85 / 80 % (PID / TDE-iPID / TDE-iPIDESMC); tuned mean RMS e1…e10 lower than common's
    in 20 / 18 / 18 of the 20 paired walks; TDE-iPIDESMC below TDE-iPID in 17 of 20 pairs
    under both (Wilcoxon p < 0.01). Thresholds: one walk fewer than measured."""
    common, c_walks = _heldout(tmp_path, plant_fmu_path, "common", "--tuning", "common")
    tuned, t_walks = _heldout(tmp_path, plant_fmu_path, "tuned", "--tuning", str(TUNED))
    assert common["tuning"] == "common" and tuned["tuning"] == str(TUNED)
    assert {k: v["walks"] for k, v in tuned["stats"].items()} == dict.fromkeys(LAWS, 20)
    rate = {t: {k: v["success_rate"] for k, v in d["stats"].items()}
            for t, d in (("common", common), ("tuned", tuned))}
    assert rate["common"]["pid"] == 0.0  # the procedure's PID is too soft to stand
    assert rate["common"]["tde-ipid"] >= 0.70 and rate["common"]["tde-ipidesmc"] >= 0.75
    assert rate["tuned"]["pid"] >= 0.70
    assert rate["tuned"]["tde-ipid"] >= 0.80 and rate["tuned"]["tde-ipidesmc"] >= 0.75
    for law in LAWS:
        assert rate["tuned"][law] >= rate["common"][law], law
        keys = sorted(k for k in t_walks if k[0] == law)
        assert len(keys) == 20 and set(keys) == {k for k in c_walks if k[0] == law}
        lower = sum(np.mean(t_walks[k]["rms_error_rad"]) < np.mean(c_walks[k]["rms_error_rad"])
                    for k in keys)
        assert lower >= 17, (law, lower)
    for d in (common, tuned):  # measured: ESMC lower in 17 of 20, p = 2.4e-4 / 5.3e-3
        w = d["wilcoxon"]
        assert w["pairs"] == 20 and w["esmc_lower_in"] >= 16 and w["p_value"] < 0.01, w
    for case in ("payload-10kg", "push-forward", "wearer-90kg"):  # every tuned law, 5/5
        assert all(tuned["stats"][law]["per_case_success"][case] == 1.0 for law in LAWS), case
    # the paper's ordering ESMC <= iPID <= PID on joints 1-5 (README): under the procedure on
    # every joint (measured: e.g. e2 1.19 <= 1.27 <= 13.2 deg); tuned only on e5 over all
    # walks (0.20 <= 0.38 <= 0.54) and on e3 over the three cases every law walks (at e5
    # there ESMC's 0.0170 deg is above TDE-iPID's 0.0166), where PID has the lowest e2
    # (0.49 vs 0.54 / 0.56 deg)
    def mean_e(data, walks, law, j, cases=None):
        if cases is None:
            return data["stats"][law]["rms_error_mean_rad"][j - 1]
        return float(np.mean([s["rms_error_rad"][j - 1] for k, s in walks.items()
                              if k[0] == law and k[1] in cases]))
    for j in range(1, 6):
        e = [mean_e(common, c_walks, law, j) for law in reversed(LAWS)]
        assert e[0] <= e[1] <= e[2], (j, e)
    e = [mean_e(tuned, t_walks, law, 5) for law in reversed(LAWS)]
    assert e[0] <= e[1] <= e[2], e
    walked = ("payload-10kg", "push-forward", "wearer-90kg")
    e = [mean_e(tuned, t_walks, law, 3, walked) for law in reversed(LAWS)]
    assert e[0] <= e[1] <= e[2], e
    e2 = {law: mean_e(tuned, t_walks, law, 2, walked) for law in LAWS}
    assert e2["pid"] < min(e2["tde-ipid"], e2["tde-ipidesmc"]), e2


@pytest.mark.slow
def test_every_tuned_law_walks_the_whole_default_walk(plant_fmu_path, tmp_path):
    """exocosim compare with the packaged defaults (tuned PID and TDE-iPIDESMC, the
    procedure's TDE-iPID): each law lands all 12 swings of the flat default walk
    (walk_success), so the comparison covers the whole walk for all three (under the common
    procedure PID fell at 2.0 s); TDE-iPIDESMC's RMS error ≤ TDE-iPID's on each of joints
    1-5, against the plan and against what each tracked (measured: 0.47 vs 0.49° at the
    ankle pitch the closest). Measured: TDE-iPIDESMC's landing error 7.3 mm RMS, PID's
    17.0 mm."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(f'[plant]\nfmu = "{plant_fmu_path}"\n')
    out = tmp_path / "cmp"
    assert main(["compare", "--config", str(cfg), "--no-figures", "--out", str(out)]) == 0
    data = json.loads((out / "comparison.json").read_text())
    for law in LAWS:
        s = data[law]
        assert s["walk_success"] is True, (law, s["fall_time_s"])
        assert s["steps_completed"] == s["steps_planned"] == 12, law
        assert s["sim_time_s"] >= 12.0, law
    for key in ("rms_error_rad", "tracking_rms_error_rad"):  # docs/walking.md, "Measured"
        esmc = np.asarray(data["tde-ipidesmc"][key][:5])
        assert np.all(esmc <= np.asarray(data["tde-ipid"][key][:5])), key
    assert data["tde-ipidesmc"]["landing_error_rms_m"] <= 0.009
    assert data["pid"]["landing_error_rms_m"] <= 0.020


@pytest.mark.slow
def test_the_whole_envelope_with_the_packaged_defaults(plant_fmu_path, tmp_path):
    """exocosim sweep examples/envelope.toml (192 walks, 2 workers), the README's envelope
    claim. Measured: walk_success in 59 / 58 / 57 of 64 cells (TDE-iPIDESMC / TDE-iPID /
    PID), mean RMS error over the envelope 0.52 / 0.87 / 0.92 deg (the paper's ordering).
    Thresholds: one cell fewer; the ordering and ESMC's error within 10 %."""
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
    assert ok["tde-ipidesmc"] >= 58 and ok["tde-ipid"] >= 57 and ok["pid"] >= 56, ok
    err = {}
    for law in LAWS:
        vals = [np.mean([float(r[f"rms_error_rad[{j}]"]) for j in range(1, 11)])
                for r in rows if r["controller.type"] == law and r["rms_error_rad[1]"]]
        err[law] = math.degrees(float(np.mean(vals)))
    assert err["tde-ipidesmc"] < err["tde-ipid"] < err["pid"], err
    assert err["tde-ipidesmc"] <= 0.57, err

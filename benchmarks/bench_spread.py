"""How much of the README's walk figures is the machine: the claims rerun in variants.

A walk is chaotic. Another BLAS kernel, numba compiling for another CPU, or the initial
joint angles moved by 1e-12 rad change the last bits of the first steps, and by the end of
the walk the RMS errors differ in their second digit and an envelope cell may flip between
walk_success and not. This benchmark reruns the README's measured claims in variants of
exactly that kind and writes, per figure, its value in each variant and the range (on the
paper's ideal joints, ``[plant] actuators = "ideal"``, where the README's claims are):

- variants (nine): the environment as it is (``nominal``); ``OPENBLAS_CORETYPE`` set to a
  second kernel this CPU runs (:func:`tests.machine.other_kernel`), alone and with
  ``NUMBA_CPU_NAME=generic``; ``[plant] q0_perturbation`` = +1e-12, -1e-12, +3e-12 rad, under
  each of the two kernels;
- claims: ``exocosim compare`` (the default walk of the three laws: RMS e1…e5, landing
  error), ``exocosim compare --heldout`` under ``--tuning common`` and
  ``examples/tuned.toml`` (success rates, paired counts, Wilcoxon), and the 192-walk
  ``exocosim sweep examples/envelope.toml`` (walk_success cells, mean RMS error).

The thresholds of ``tests/walking/test_heldout.py`` are set outside the ranges this
writes. Each variant's outputs stay in ``--out`` (``<variant>/compare``, ``heldout_common``,
``heldout_tuned``, ``envelope``); a rerun with the same ``--out`` reuses finished ones.

Run: ``python benchmarks/bench_spread.py [--out results/spread] [--workers 2]
[--only compare,heldout,envelope]`` (about 6-10 min per variant for all three on 2 cores).
Writes ``docs/results/spread.md``.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import subprocess
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from _results import REPO, write_results

LAWS = ("pid", "tde-ipid", "tde-ipidesmc")
SHORT = {"pid": "PID", "tde-ipid": "iPID", "tde-ipidesmc": "ESMC"}
CLAIMS = ("compare", "heldout", "envelope")


def variants() -> list[tuple[str, dict[str, str], float]]:
    """(name, environment overrides, q0_perturbation [rad]) of every variant."""
    sys.path.insert(0, str(REPO))
    from tests.machine import other_kernel

    other = other_kernel()
    return [("nominal", {}, 0.0),
            (other, {"OPENBLAS_CORETYPE": other}, 0.0),
            (f"{other}+generic", {"OPENBLAS_CORETYPE": other, "NUMBA_CPU_NAME": "generic"}, 0.0),
            ("q0+1e-12", {}, 1e-12), ("q0-1e-12", {}, -1e-12), ("q0+3e-12", {}, 3e-12),
            *((f"{other} q0{d:+.0e}", {"OPENBLAS_CORETYPE": other}, d)
              for d in (1e-12, -1e-12, 3e-12))]


def _run(args: list[str], env: Mapping[str, str], done: Path, log: Path) -> None:
    """``exocosim ARGS`` with ``env`` added, unless ``done`` exists; output to ``log``."""
    if done.exists():
        return
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w", encoding="utf-8") as f:
        proc = subprocess.run([sys.executable, "-m", "orchestrator.cli", *args], cwd=REPO,
                              env={**os.environ, **env}, stdout=f, stderr=subprocess.STDOUT,
                              check=False)
    if not done.exists():
        raise RuntimeError(f"exocosim {' '.join(args)} gave exit {proc.returncode}; see {log}")


def measure(out: Path, name: str, env: Mapping[str, str], dq0: float, workers: int,
            only: set[str]) -> None:
    """Run the claims of ``only`` for one variant into ``out/name``."""
    d = out / name
    d.mkdir(parents=True, exist_ok=True)
    base = d / "base.toml"
    # the README's spread is of the paper's ideal joints (examples/envelope.toml sets it too)
    base.write_text(f'[plant]\nactuators = "ideal"\nq0_perturbation = {dq0!r}\n',
                    encoding="utf-8")
    if "compare" in only:
        _run(["compare", "--config", str(base), "--no-figures", "--out", str(d / "compare")],
             env, d / "compare" / "comparison.json", d / "compare.log")
    if "heldout" in only:
        for tag, tuning in (("common", "common"), ("tuned", "examples/tuned.toml")):
            o = d / f"heldout_{tag}"
            _run(["compare", "--config", str(base), "--heldout", "--tuning", tuning,
                  "--workers", str(workers), "--no-figures", "--out", str(o)],
                 env, o / "heldout.json", d / f"heldout_{tag}.log")
    if "envelope" in only:
        text = (REPO / "examples" / "envelope.toml").read_text(encoding="utf-8")
        spec = d / "envelope.toml"
        spec.write_text(text.replace("\n[set]\n", f'\n[set]\n"plant.q0_perturbation" = '
                                                  f"{dq0!r}\n", 1), encoding="utf-8")
        _run(["sweep", str(spec), "--workers", str(workers), "--out", str(d / "envelope")],
             env, d / "envelope" / "sweep.csv", d / "envelope.log")


def compare_figures(d: Path) -> dict[str, object]:
    """The README's default-walk figures from ``d/compare/comparison.json``."""
    data = json.loads((d / "compare" / "comparison.json").read_text(encoding="utf-8"))
    f: dict[str, object] = {}
    for law in LAWS:
        s = data[law]
        f[f"default walk {SHORT[law]}: walk_success"] = bool(s["walk_success"])
        for j in range(5):
            f[f"default walk {SHORT[law]}: RMS e{j + 1} [deg]"] = math.degrees(
                s["rms_error_rad"][j])
        f[f"default walk {SHORT[law]}: landing RMS [mm]"] = 1e3 * s["landing_error_rms_m"]
    esmc, ipid = (np.asarray(data[k]["rms_error_rad"][:5]) for k in ("tde-ipidesmc", "tde-ipid"))
    f["default walk: e_j ESMC <= iPID, joints of 1-5"] = int(np.sum(esmc <= ipid))
    return f


def _walks(o: Path) -> dict[tuple[str, str, int], dict]:
    walks = {}
    for run in (o / "heldout" / "runs").glob("*/run.json"):
        v = json.loads(run.read_text(encoding="utf-8"))["values"]
        s = json.loads((run.parent / "summary.json").read_text(encoding="utf-8"))
        walks[(v["controller.type"], v["case"], v["disturbance.seed"])] = s
    return walks


def heldout_figures(d: Path) -> dict[str, object]:
    """The README's held-out figures from ``d/heldout_common`` and ``d/heldout_tuned``."""
    f: dict[str, object] = {}
    data, walks = {}, {}
    for tag in ("common", "tuned"):
        o = d / f"heldout_{tag}"
        data[tag] = json.loads((o / "heldout.json").read_text(encoding="utf-8"))
        walks[tag] = _walks(o)
        for law in LAWS:
            st = data[tag]["stats"][law]
            f[f"held-out {tag} {SHORT[law]}: success [%]"] = 100.0 * st["success_rate"]
            e = np.degrees(st["rms_error_mean_rad"])
            f[f"held-out {tag} {SHORT[law]}: mean RMS e1-e5 [deg]"] = float(np.mean(e[:5]))
            f[f"held-out {tag} {SHORT[law]}: mean RMS e6-e10 [deg]"] = float(np.mean(e[5:]))
        w = data[tag]["wilcoxon"]
        f[f"held-out {tag}: ESMC < iPID, pairs of 20"] = w["esmc_lower_in"]
        f[f"held-out {tag}: Wilcoxon p"] = w["p_value"]
    for law in LAWS:
        keys = [k for k in walks["tuned"] if k[0] == law and k in walks["common"]]
        f[f"held-out {SHORT[law]}: tuned lower than common, pairs of 20"] = sum(
            np.mean(walks["tuned"][k]["rms_error_rad"]) < np.mean(walks["common"][k]["rms_error_rad"])
            for k in keys)
    for tag in ("common", "tuned"):
        for j in range(1, 6):
            e = [data[tag]["stats"][law]["rms_error_mean_rad"][j - 1] for law in LAWS]
            f[f"held-out {tag}: e{j} ESMC <= iPID <= PID"] = bool(e[2] <= e[1] <= e[0])
    cases = sorted({k[1] for k in walks["tuned"]})
    walked = [c for c in cases
              if all(data["tuned"]["stats"][law]["per_case_success"][c] == 1.0 for law in LAWS)]
    f["held-out tuned: cases every law walks 5 of 5"] = ", ".join(walked) or "none"
    for j in (2, 3):
        e = {law: float(np.mean([s["rms_error_rad"][j - 1] for k, s in walks["tuned"].items()
                                 if k[0] == law and k[1] in walked])) for law in LAWS}
        f[f"held-out tuned, those cases: e{j} ESMC <= iPID <= PID"] = bool(
            e["tde-ipidesmc"] <= e["tde-ipid"] <= e["pid"])
        f[f"held-out tuned, those cases: e{j} lowest"] = min(e, key=e.__getitem__)
    return f


def envelope_figures(d: Path) -> dict[str, object]:
    """The README's envelope figures from ``d/envelope/sweep.csv``."""
    with open(d / "envelope" / "sweep.csv", encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    f: dict[str, object] = {}
    err = {}
    for law in LAWS:
        mine = [r for r in rows if r["controller.type"] == law]
        f[f"envelope {SHORT[law]}: walk_success, cells of {len(mine)}"] = sum(
            r["walk_success"] == "true" for r in mine)
        vals = [np.mean([float(r[f"rms_error_rad[{j}]"]) for j in range(1, 11)])
                for r in mine if r["rms_error_rad[1]"]]
        err[law] = math.degrees(float(np.mean(vals)))
        f[f"envelope {SHORT[law]}: mean RMS error [deg]"] = err[law]
    f["envelope: mean RMS ESMC < iPID < PID"] = bool(
        err["tde-ipidesmc"] < err["tde-ipid"] < err["pid"])
    return f


def _fmt(v: object) -> str:
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.2g}" if abs(v) < 0.01 else f"{v:.2f}"
    return str(v)


def _range(vals: list[object]) -> str:
    if all(isinstance(v, bool) for v in vals):
        return f"{sum(vals)} of {len(vals)}"
    if any(isinstance(v, str) for v in vals):
        return "–" if len(set(vals)) == 1 else "varies"
    nums = [float(v) for v in vals]  # type: ignore[arg-type]
    return f"{_fmt(min(vals, key=float))} – {_fmt(max(vals, key=float))}" \
        if min(nums) != max(nums) else "–"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--out", type=Path, default=REPO / "results" / "spread")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", default=",".join(CLAIMS),
                    help="comma-separated claims to run: compare, heldout, envelope")
    a = ap.parse_args()
    only = {c.strip() for c in a.only.split(",") if c.strip()}
    if only - set(CLAIMS):
        ap.error(f"--only: unknown claims {sorted(only - set(CLAIMS))}")
    readers: dict[str, Callable[[Path], dict[str, object]]] = {
        "compare": compare_figures, "heldout": heldout_figures, "envelope": envelope_figures}
    table: dict[str, dict[str, object]] = {}
    names = []
    for name, env, dq0 in variants():
        print(f"{name}: {', '.join(f'{k}={v}' for k, v in env.items()) or 'environment as is'}"
              f", q0_perturbation {dq0:g} rad", flush=True)
        measure(a.out, name, env, dq0, a.workers, only)
        names.append(name)
        for claim in CLAIMS:
            if claim in only:
                for k, v in readers[claim](a.out / name).items():
                    table.setdefault(k, {})[name] = v
    rows = [[k, *(_fmt(v.get(n, "")) for n in names), _range([v[n] for n in names if n in v])]
            for k, v in table.items()]
    for r in rows:
        print(" | ".join(r))
    sys.path.insert(0, str(REPO))
    from tests.machine import blas, cpu

    note = (f"CPU {cpu()}; the environment's BLAS: {blas()}. Each column is one variant "
            "(a second OpenBLAS kernel, numba for a generic CPU, or the initial joint angles "
            "moved by q0_perturbation [rad]); the last column is the range over all of "
            "them, the spread a claim must stay outside of to hold on another machine.")
    path = write_results("spread", ["figure", *names, "range"], rows, note=note)
    print(f"-> {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark of the default walking run: µs per communication step, three ways (one run).

- master+FMU: ``orchestrator.exo.scenario.run_scenario`` of the default scenario (flat,
  TDE-iPIDESMC, stabiliser, h = 1 ms) through the real FMU (fmpy), recording included;
  wall time of the master loop divided by the steps it made.
- plain loop: the same plant class (:class:`plant_fmu.plant.ExoPlant`), controller and
  stabiliser in one Python loop without FMI, over the same reference and number of steps.
- bare: ``skeleton.setCommands(tau); world.step()`` on a fresh plant replaying the plain
  loop's torques from the same initial state (DART is deterministic, so it walks the same
  trajectory with the same contacts), no outputs read.

Printed: µs per step of each and the ratios (targets: master+FMU ≤ 2.0× bare, ≤ 1.15× the
plain loop). Each is timed ``--rounds`` times, fastest kept (a shared machine adds noise).

Run: ``python benchmarks/bench_walk.py [--rounds 2] [--stop 3.0]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def master_fmu(stop: float) -> tuple[float, int]:
    """(seconds, steps) of the master loop on the default walking scenario."""
    from orchestrator.exo.scenario import load_scenario, run_scenario
    sc = load_scenario(None, {"master": {"stop_time": stop}, "output": {"figures": False}})
    sr = run_scenario(sc)
    return float(sr.summary["wall_time_s"]), int(sr.summary["n_comm_steps"])


def plain_loop(stop: float, torques: list | None = None) -> tuple[float, int]:
    """(seconds, steps) of ExoPlant + controller + stabiliser in one loop (appends the
    applied torques to ``torques`` if given)."""
    from controller.factory import make_controller
    from controller.gait.planner import plan_gait
    from controller.stabilizer.config import StabilizerConfig
    from controller.stabilizer.reference import walking_reference
    from controller.stabilizer.stabilizer import Stabilizer
    from plant_fmu.outputs import REAL_SLICES as S
    from plant_fmu.plant import ExoPlant
    params_plant = ExoPlant()
    params = params_plant.params
    plan = plan_gait(None, params)
    cfg = StabilizerConfig()
    ref = walking_reference(plan, params, cfg)
    plant = params_plant
    plant.reset(ref.q[0])
    ctrl = make_controller("tde-ipidesmc", dt=1e-3,
                           params=params)
    stab = Stabilizer(ref, params, cfg, 1e-3)
    n = round(stop / 1e-3)
    sq, srpy, sfr, sfl = S["q"], S["pelvis_rpy"], S["F_z_right"], S["F_z_left"]
    scr, scl, sdq, sddq = S["cop_right"], S["cop_left"], S["dq"], S["ddq"]
    t0 = time.perf_counter()
    k = 0
    for k in range(n):
        y = plant.output_vector()
        if plant.output_flags()[2]:
            break
        qr, dqr, ddqr = stab.step(k, y[sq], y[srpy], (y[sfr][0], y[sfl][0]), (y[scr], y[scl]))
        u = ctrl.step(k * 1e-3, y[sq], y[sdq], y[sddq], qr, dqr, ddqr)
        plant.set_torques(u)
        plant.advance(1e-3)
        if torques is not None:
            torques.append(u)
    return time.perf_counter() - t0, k + 1


def bare(torques: list) -> tuple[float, int]:
    """(seconds, steps) of bare world.step() replaying ``torques`` from the same start."""
    from controller.gait.planner import plan_gait
    from controller.stabilizer.config import StabilizerConfig
    from controller.stabilizer.reference import walking_reference
    from plant_fmu.plant import ExoPlant
    plant = ExoPlant()
    ref = walking_reference(plan_gait(None, plant.params), plant.params, StabilizerConfig())
    plant.reset(ref.q[0])
    world, skel = plant.model.world, plant.model.skeleton
    idx = plant.model.dof_index
    cmds = []
    for u in torques:
        c = np.zeros(skel.getNumDofs())
        c[idx] = u
        cmds.append(c)
    t0 = time.perf_counter()
    for c in cmds:
        skel.setCommands(c)
        world.step()
    return time.perf_counter() - t0, len(cmds)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--stop", type=float, default=3.0, help="simulated time per run [s]")
    a = ap.parse_args()
    best: dict[str, float] = {}
    for _ in range(a.rounds):
        s, n = master_fmu(a.stop)
        best["master+FMU"] = min(best.get("master+FMU", np.inf), 1e6 * s / n)
        torques: list = []
        s, n = plain_loop(a.stop, torques)
        best["plain loop"] = min(best.get("plain loop", np.inf), 1e6 * s / n)
        s, n = bare(torques)
        best["bare world.step()"] = min(best.get("bare world.step()", np.inf), 1e6 * s / n)
        best["_n"] = n
    n = int(best.pop("_n"))
    for name, us in best.items():
        print(f"{name:20s} {us:8.1f} µs/step")
    m, p, b = best["master+FMU"], best["plain loop"], best["bare world.step()"]
    print(f"master+FMU / bare = {m / b:.2f} (target <= 2.0); master+FMU / plain = {m / p:.2f} "
          f"(target <= 1.15); plain / bare = {p / b:.2f}; steps per run ~{n}")
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_walk", ("loop", "µs per step", "ratio"), [
        ("master + FMU (`run_scenario`, fmpy)", f"{m:.1f}", ""),
        ("plain loop (plant class + controller + stabiliser, no FMI)", f"{p:.1f}",
         f"master/plain {m / p:.2f} (target ≤ 1.15)"),
        ("bare `world.step()` replaying the same torques", f"{b:.1f}",
         f"master/bare {m / b:.2f} (target ≤ 2.0)"),
    ], note=f"Default walking scenario (flat, TDE-iPIDESMC, stabiliser, h = 1 ms), "
            f"{a.stop:g} s simulated (~{n} steps), fastest of {a.rounds} rounds.")


if __name__ == "__main__":
    main()

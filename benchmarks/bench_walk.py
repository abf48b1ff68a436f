"""Benchmark of the default walking run: µs per communication step, three ways (one run).

- master+FMU: ``orchestrator.exo.scenario``'s system of the default scenario (flat,
  TDE-iPIDESMC, stabiliser, h = 1 ms) through the real FMU (fmpy), recording included;
  wall time of the master loop divided by the steps it made.
- plain loop: the same plant class (:class:`plant_fmu.plant.ExoPlant`), controller and
  stabiliser in one Python loop without FMI, over the same reference and number of steps.
- bare: ``skeleton.setCommands(tau); world.step()`` on a fresh plant replaying the plain
  loop's torques from the same initial state (DART is deterministic, so it walks the same
  trajectory with the same contacts), no outputs read.

Printed: µs per step of each, wall-clock and this thread's CPU time (``time.thread_time``:
the FMU runs in this thread, and on a loaded shared machine CPU time is the steadier
measure), and the ratios (targets: master+FMU ≤ 5× bare, plain loop ≤ 4× bare,
master+FMU ≤ 1.15× the plain loop). Each is timed ``--rounds`` times, fastest kept; a
short first run loads the compiled kernels (numba cache) before any timing.

Profile of the plain loop (cProfile, 3 s walk, 3000 steps; tottime, inflated by the
profiler), before the compiled kernels: of 8.7 s, the stabiliser 5.3 s cumulative (its
``step`` 0.81 s own time, the CoM estimator's nominal FK ``ComEstimator.frames``/``_body``
1.5 s over 21 000 small 4 × 4 numpy products, ``_reanchor`` + ``leg_ik`` 1.7 s,
``np.array``/``np.append``/``np.clip``/``np.eye`` 1.2 s over ~130 000 calls), the
controller 1.1 s (``_check``, ``_update_integral``, ~40 numpy calls per step), DART's
``world.step`` 0.87 s, the plant's outputs 0.9 s (``_update_outputs``, ``getTransform`` ×3,
``foot_loads``). After: of 5.2 s, ``world.step`` 1.1 s, the plant's outputs and contacts
1.2 s, the stabiliser 0.55 s (its kernel 0.23 s, the rest the Python call and copies), the
controller 0.19 s; the remainder is the one-off planning (``preview_com``, splines).

Run: ``python benchmarks/bench_walk.py [--rounds 2] [--stop 3.0]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def master_fmu(stop: float) -> tuple[float, float, int]:
    """(wall seconds, CPU seconds of this thread, steps) of the master loop on the default
    walking scenario (the FMU runs in this thread: pythonfmu calls back into Python)."""
    from orchestrator.exo.scenario import load_scenario
    from orchestrator.exo.scenario.build import build_system
    sc = load_scenario(None, {"master": {"stop_time": stop}, "output": {"figures": False}})
    built = build_system(sc)
    master = built.system.master(built.config)
    t0, c0 = time.perf_counter(), time.thread_time()
    result = master.run()
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    if result.status != "completed":
        raise RuntimeError(f"the benchmark walk did not complete: {result.reason}")
    return wall, cpu, result.n_steps


def plain_loop(stop: float, torques: list | None = None) -> tuple[float, float, int]:
    """(wall s, CPU s, steps) of ExoPlant + controller + stabiliser in one loop (appends
    the applied torques to ``torques`` if given)."""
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
    t0, c0 = time.perf_counter(), time.thread_time()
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
    return time.perf_counter() - t0, time.thread_time() - c0, k + 1


def bare(torques: list) -> tuple[float, float, int]:
    """(wall s, CPU s, steps) of bare world.step() replaying ``torques`` from the same
    start."""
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
    t0, c0 = time.perf_counter(), time.thread_time()
    for c in cmds:
        skel.setCommands(c)
        world.step()
    return time.perf_counter() - t0, time.thread_time() - c0, len(cmds)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--stop", type=float, default=3.0, help="simulated time per run [s]")
    a = ap.parse_args()
    t0 = time.perf_counter()
    warm = master_fmu(0.01)  # imports, numba kernels loaded from the cache (or compiled)
    print(f"first short run incl. imports and kernel loading: {time.perf_counter() - t0:.1f} s"
          f" ({warm[2]} steps)")
    best: dict[str, tuple[float, float]] = {}
    n = 0

    def keep(name: str, wall: float, cpu: float, steps: int) -> None:
        w, c = best.get(name, (np.inf, np.inf))
        best[name] = (min(w, 1e6 * wall / steps), min(c, 1e6 * cpu / steps))

    for _ in range(a.rounds):
        keep("master+FMU", *master_fmu(a.stop))
        torques: list = []
        keep("plain loop", *plain_loop(a.stop, torques))
        wall, cpu, n = bare(torques)
        keep("bare world.step()", wall, cpu, n)
    print(f"µs per step, fastest of {a.rounds} rounds, {n} steps each: wall | CPU (this thread)")
    for name, (w, c) in best.items():
        print(f"{name:20s} {w:8.1f} | {c:8.1f}")
    (mw, mc), (pw, pc), (bw, bc) = best["master+FMU"], best["plain loop"], best["bare world.step()"]
    print(f"master+FMU / bare = {mw / bw:.2f} | {mc / bc:.2f} (target <= 5, stretch 3); "
          f"plain / bare = {pw / bw:.2f} | {pc / bc:.2f} (target <= 4); "
          f"master+FMU / plain = {mw / pw:.2f} | {mc / pc:.2f} (target <= 1.15)")
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_walk", ("loop", "µs per step, wall", "µs per step, CPU", "ratio (CPU)"), [
        ("master + FMU (the scenario's system, fmpy)", f"{mw:.1f}", f"{mc:.1f}",
         f"master/bare {mc / bc:.2f} (target ≤ 5)"),
        ("plain loop (plant class + controller + stabiliser, no FMI)", f"{pw:.1f}", f"{pc:.1f}",
         f"plain/bare {pc / bc:.2f} (target ≤ 4); master/plain {mc / pc:.2f} (target ≤ 1.15)"),
        ("bare `world.step()` replaying the same torques", f"{bw:.1f}", f"{bc:.1f}", "1"),
    ], note=f"Default walking scenario (flat, TDE-iPIDESMC, stabiliser, h = 1 ms), "
            f"{a.stop:g} s simulated (~{n} steps), fastest of {a.rounds} rounds.")


if __name__ == "__main__":
    main()

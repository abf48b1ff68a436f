"""Benchmark of the plant: bare DART step vs plain-class step vs FMU round trip via fmpy.

Standing floating-base case at 1 ms. The torque is the joint PD torque of a settled stance
(1 s under Kp 1e4, Kd 100), held constant; every timed block runs ``BLOCK`` steps from the
same saved state, so all variants see the same 8 contacts. The three variants are timed in
interleaved rounds (bare, plain, FMU, bare, …) so that load from other processes hits them
alike. Printed: the fastest block of each by wall-clock time and by this thread's CPU time
(``time.thread_time``, which excludes time the process waited for a core on a shared
machine), and the ratios to the bare step.

- bare: ``skeleton.setCommands(tau); world.step()``
- plain: ``ExoPlant.set_torques(tau); advance(1e-3); output_vector(); output_flags()``
- FMU: fmpy ``fmi2SetReal`` (13 inputs), ``fmi2DoStep``, ``fmi2GetReal`` (62 outputs),
  ``fmi2GetBoolean`` (3 flags): one call per type (:class:`plant_fmu.fmu_client.FmuPlantClient`,
  which calls fmpy's ctypes prototypes of these four functions directly, with fmpy's status
  check, and copies the outputs into a new array)

Run: ``python benchmarks/bench_plant.py [--fmu dist/ExoPlant.fmu] [--rounds N]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from plant_fmu.plant import ExoPlant

BLOCK = 200
KP, KD = 1e4, 100.0  # [N·m/rad], [N·m·s/rad] test PD used to settle the stance


def settled_plant() -> tuple[ExoPlant, np.ndarray]:
    """A plant standing for 1 s under a joint PD, and the last PD torque [N·m]."""
    plant = ExoPlant()
    q0 = np.array(plant.params.q0)
    tau = np.zeros(10)
    for _ in range(1000):
        y = plant.output_vector()
        tau = KP * (q0 - y[0:10]) - KD * y[10:20]
        plant.set_torques(tau)
        plant.advance(1e-3)
    return plant, tau


def block_bare(plant: ExoPlant, state: object, tau: np.ndarray) -> float:
    """(wall, CPU) seconds for BLOCK bare DART steps."""
    plant.restore_state(state)  # type: ignore[arg-type]
    world, skel = plant.model.world, plant.model.skeleton
    cmd = np.zeros(skel.getNumDofs())
    cmd[plant.model.dof_index] = tau
    t0, c0 = time.perf_counter(), time.thread_time()
    for _ in range(BLOCK):
        skel.setCommands(cmd)
        world.step()
    return time.perf_counter() - t0, time.thread_time() - c0


def block_plain(plant: ExoPlant, state: object, tau: np.ndarray) -> float:
    """(wall, CPU) seconds for BLOCK plain-class steps with all outputs read."""
    plant.restore_state(state)  # type: ignore[arg-type]
    t0, c0 = time.perf_counter(), time.thread_time()
    for _ in range(BLOCK):
        plant.set_torques(tau)
        plant.advance(1e-3)
        plant.output_vector()
        plant.output_flags()
    return time.perf_counter() - t0, time.thread_time() - c0


def block_fmu(client: object, saved: object, tau: np.ndarray) -> float:
    """(wall, CPU) seconds for BLOCK FMU round trips."""
    client.set_state(saved)  # type: ignore[attr-defined]
    t = client.time  # type: ignore[attr-defined]
    t0, c0 = time.perf_counter(), time.thread_time()
    for k in range(BLOCK):
        client.set_inputs(tau)  # type: ignore[attr-defined]
        client.do_step(t + k * 1e-3, 1e-3)  # type: ignore[attr-defined]
        client.get_outputs()  # type: ignore[attr-defined]
    return time.perf_counter() - t0, time.thread_time() - c0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=Path, default=Path("dist/ExoPlant.fmu"))
    parser.add_argument("--rounds", type=int, default=10)
    args = parser.parse_args()
    plant, tau = settled_plant()
    state = plant.save_state()
    n_contacts = len(plant.model.world.getLastCollisionResult().getContacts())
    times: dict[str, list[tuple[float, float]]] = {"bare": [], "plain": [], "fmu": []}
    client = saved = None
    if args.fmu.exists():
        from plant_fmu.fmu_client import FmuPlantClient

        client = FmuPlantClient(args.fmu, logging_on=False)
        q0 = np.array(plant.params.q0)
        y, _ = client.get_outputs()
        for k in range(1000):  # the same settling as settled_plant()
            client.set_inputs(KP * (q0 - y[0:10]) - KD * y[10:20])
            client.do_step(k * 1e-3, 1e-3)
            y, _ = client.get_outputs()
        saved = client.get_state()
    try:
        for _ in range(args.rounds):
            times["bare"].append(block_bare(plant, state, tau))
            times["plain"].append(block_plain(plant, state, tau))
            if client is not None:
                times["fmu"].append(block_fmu(client, saved, tau))
    finally:
        if client is not None:
            client.free_state(saved)
            client.close()

    def us(key: str, which: int) -> float:
        return min(t[which] for t in times[key]) / BLOCK * 1e6

    print(f"standing, floating base, dt = 1 ms, {n_contacts} contacts, "
          f"{args.rounds} interleaved rounds of {BLOCK} steps; fastest block, wall | CPU")
    bare_w, bare_c = us("bare", 0), us("bare", 1)
    print(f"bare world.step()            : {bare_w:7.1f} us | {bare_c:7.1f} us")
    for key, label, target in (("plain", "plain ExoPlant step + outputs", 1.3),
                               ("fmu", "FMU round trip via fmpy     ", 1.6)):
        if not times[key]:
            print(f"{label}: skipped, {args.fmu} not built (bash build_fmu.sh)")
            continue
        w, c = us(key, 0), us(key, 1)
        print(f"{label}: {w:7.1f} us | {c:7.1f} us   ratio {w / bare_w:.2f} | "
              f"{c / bare_c:.2f} (target <= {target})")
    from _results import write_results  # benchmarks/_results.py
    rows = [("bare `world.step()`", f"{bare_w:.1f}", f"{bare_c:.1f}", "1", "")]
    for key, label, target in (("plain", "`ExoPlant` step + all outputs read", 1.3),
                               ("fmu", "FMU round trip via fmpy (13 inputs, doStep, 62 + 3 outputs)",
                                1.6)):
        if times[key]:
            w, c = us(key, 0), us(key, 1)
            rows.append((label, f"{w:.1f}", f"{c:.1f}", f"{w / bare_w:.2f} / {c / bare_c:.2f}",
                         f"≤ {target}"))
    write_results("bench_plant", ("variant", "µs per step, wall", "µs per step, CPU",
                                  "ratio to bare, wall / CPU", "target"), rows,
                  note=f"Standing, floating base, dt = 1 ms, {n_contacts} contacts; "
                       f"{args.rounds} interleaved rounds of {BLOCK} steps, fastest block. "
                       "Under load from other processes the CPU column is the one to read.")

if __name__ == "__main__":
    main()

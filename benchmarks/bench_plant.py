"""Benchmark of the plant: bare DART step vs plain-class step vs FMU round trip via fmpy.

Standing floating-base case at 1 ms. The torque is the joint PD torque of a settled stance,
held constant; every variant runs blocks of ``BLOCK`` steps from the same restored state so
that all see the same contacts. Prints µs per step and the ratios to the bare step.

Run: ``python benchmarks/bench_plant.py [--fmu dist/ExoPlant.fmu] [--blocks N]``.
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


def bench_bare(plant: ExoPlant, tau: np.ndarray, blocks: int) -> float:
    state = plant.save_state()
    world, skel = plant.model.world, plant.model.skeleton
    cmd = np.zeros(skel.getNumDofs())
    cmd[plant.model.dof_index] = tau
    total = 0.0
    for _ in range(blocks):
        plant.restore_state(state)
        t0 = time.perf_counter()
        for _ in range(BLOCK):
            skel.setCommands(cmd)
            world.step()
        total += time.perf_counter() - t0
    plant.restore_state(state)
    return total / (blocks * BLOCK) * 1e6


def bench_plain(plant: ExoPlant, tau: np.ndarray, blocks: int) -> float:
    state = plant.save_state()
    total = 0.0
    for _ in range(blocks):
        plant.restore_state(state)
        t0 = time.perf_counter()
        for _ in range(BLOCK):
            plant.set_torques(tau)
            plant.advance(1e-3)
            plant.output_vector()
            plant.output_flags()
        total += time.perf_counter() - t0
    plant.restore_state(state)
    return total / (blocks * BLOCK) * 1e6


def bench_fmu(fmu: Path, tau: np.ndarray, blocks: int) -> float:
    from plant_fmu.fmu_client import FmuPlantClient

    total = 0.0
    with FmuPlantClient(fmu) as client:
        q0 = np.array(ExoPlant().params.q0)
        y, _ = client.get_outputs()
        for k in range(1000):  # the same settling as settled_plant()
            client.set_inputs(KP * (q0 - y[0:10]) - KD * y[10:20])
            client.do_step(k * 1e-3, 1e-3)
            y, _ = client.get_outputs()
        saved = client.get_state()
        for _ in range(blocks):
            client.set_state(saved)
            t = client.time
            t0 = time.perf_counter()
            for k in range(BLOCK):
                client.set_inputs(tau)
                client.do_step(t + k * 1e-3, 1e-3)
                client.get_outputs()
            total += time.perf_counter() - t0
        client.free_state(saved)
    return total / (blocks * BLOCK) * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=Path, default=Path("dist/ExoPlant.fmu"))
    parser.add_argument("--blocks", type=int, default=10)
    args = parser.parse_args()
    plant, tau = settled_plant()
    n_contacts = len(plant.model.world.getLastCollisionResult().getContacts())
    bare = bench_bare(plant, tau, args.blocks)
    plain = bench_plain(plant, tau, args.blocks)
    print(f"standing, floating base, dt = 1 ms, {n_contacts} contacts, "
          f"{args.blocks} x {BLOCK} steps per variant")
    print(f"bare world.step()            : {bare:7.1f} us")
    print(f"plain ExoPlant step + outputs: {plain:7.1f} us   ratio {plain / bare:.2f} "
          f"(target <= 1.3)")
    if args.fmu.exists():
        fmu = bench_fmu(args.fmu, tau, args.blocks)
        print(f"FMU round trip via fmpy      : {fmu:7.1f} us   ratio {fmu / bare:.2f} "
              f"(target <= 1.6)")
    else:
        print(f"FMU round trip: skipped, {args.fmu} not built (bash build_fmu.sh)")


if __name__ == "__main__":
    main()

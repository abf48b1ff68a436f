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
- FMU: ``fmi2SetReal`` (13 inputs), ``fmi2DoStep``, ``fmi2GetReal`` (62 outputs),
  ``fmi2GetBoolean`` (3 flags): one call per type through the engine's FMI client
  (:class:`orchestrator.cosim.fmu_component.FMUComponent` on
  :class:`orchestrator.cosim.fmi2.FMI2Instance`: library loaded by fmpy, ctypes prototypes
  and the status check of our own), outputs gathered into the component's ``y`` array

Run: ``python benchmarks/bench_plant.py [--fmu dist/ExoPlant.fmu] [--rounds N]``.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from orchestrator.cosim.fmu_component import FMUComponent
from plant_fmu.fmu_variables import VARIABLES
from plant_fmu.outputs import N_REAL_OUTPUTS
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


def block_fmu(fmu: FMUComponent, saved: object, t: float, tau: np.ndarray) -> float:
    """(wall, CPU) seconds for BLOCK FMU round trips from the saved state at ``t`` [s]."""
    fmu.fmi.set_fmu_state(saved)  # type: ignore[arg-type]
    t0, c0 = time.perf_counter(), time.thread_time()
    for k in range(BLOCK):
        fmu.u[:10] = tau
        fmu.write_inputs()
        fmu.do_step(t + k * 1e-3, 1e-3)
        fmu.read_outputs()
    return time.perf_counter() - t0, time.thread_time() - c0


def settled_fmu(path: Path, q0: np.ndarray) -> tuple[FMUComponent, object, float]:
    """The plant FMU after the settling of :func:`settled_plant`, its state and time [s]."""
    names = [v.name for v in VARIABLES]
    fmu = FMUComponent("plant", path, logging_on=False)
    fmu.bind([f"tau[{j}]" for j in range(1, 11)] + [f"F_ext[{i}]" for i in range(1, 4)],
             names[:N_REAL_OUTPUTS] + ["contact_right", "contact_left", "fallen"])
    fmu.setup(0.0, None)
    fmu.initialize()
    fmu.read_outputs()
    for k in range(1000):  # the same settling as settled_plant()
        fmu.u[:10] = KP * (q0 - fmu.y[0:10]) - KD * fmu.y[10:20]
        fmu.write_inputs()
        fmu.do_step(k * 1e-3, 1e-3)
        fmu.read_outputs()
    return fmu, fmu.fmi.get_fmu_state(), 999 * 1e-3 + 1e-3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=Path, default=Path("dist/ExoPlant.fmu"))
    parser.add_argument("--rounds", type=int, default=10)
    args = parser.parse_args()
    plant, tau = settled_plant()
    state = plant.save_state()
    n_contacts = len(plant.model.world.getLastCollisionResult().getContacts())
    times: dict[str, list[tuple[float, float]]] = {"bare": [], "plain": [], "fmu": []}
    fmu = saved = None
    t_saved = 0.0
    if args.fmu.exists():
        fmu, saved, t_saved = settled_fmu(args.fmu, np.array(plant.params.q0))
    try:
        for _ in range(args.rounds):
            times["bare"].append(block_bare(plant, state, tau))
            times["plain"].append(block_plain(plant, state, tau))
            if fmu is not None:
                times["fmu"].append(block_fmu(fmu, saved, t_saved, tau))
    finally:
        if fmu is not None:
            fmu.fmi.free_fmu_state(saved)  # type: ignore[arg-type]
            fmu.free()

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

"""Benchmark of the gait planner (issue 3): ms per plan and evaluations of J per second.

Run on demand: ``python benchmarks/bench_gait.py``. Plans the default flat gait (start
+ 10 steps + stop, 1 kHz samples) with its ZMP and margin, then evaluates the optimiser's
cost J (``GaitCost``, samples every ``dt_opt`` = 10 ms) repeatedly, in one process on one
core. Prints the numbers and the ratio to the target of 200 J evaluations per second.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from controller.gait import default_config, plan_gait
from controller.gait.optimize import GaitCost
from plant_fmu.params import ExoParams

TARGET_J_PER_S = 200.0


def _best_of(fn, repeat: int) -> float:
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    """Run the benchmark and print its results."""
    cfg = default_config("flat", steps=10)
    params = ExoParams()
    plan = plan_gait(cfg, params)
    t_plan = _best_of(lambda: plan_gait(cfg, params), 5)
    cost = GaitCost(cfg, params)
    x = np.array([cfg.x_sd, cfg.x_ed, cfg.y_sd, cfg.y_ed])
    rng = np.random.default_rng(0)
    xs = x + rng.normal(0.0, 0.002, (200, 4))
    cost(x)
    t0, c0 = time.perf_counter(), time.process_time()
    for xi in xs:
        cost(xi)
    per_j = (time.perf_counter() - t0) / len(xs)
    per_j_cpu = (time.process_time() - c0) / len(xs)
    t_setup = _best_of(lambda: GaitCost(cfg, params), 3)
    print(f"plan_gait (start + 10 steps + stop, {plan.t.shape[0]} samples at 1 kHz, "
          f"{plan.n_steps} swings): {1e3 * t_plan:.1f} ms per plan "
          f"({1e6 * t_plan / plan.t.shape[0]:.1f} µs per sample)")
    print(f"GaitCost setup: {1e3 * t_setup:.1f} ms; J on {cost.t.shape[0]} samples "
          f"(dt_opt = {1e3 * cfg.dt_opt:.0f} ms): {1e3 * per_j:.2f} ms per evaluation, "
          f"{1.0 / per_j:.0f} evaluations/s wall, {1.0 / per_j_cpu:.0f}/s of CPU time "
          f"(the difference is other load on the machine)")
    print(f"ratio to the target of {TARGET_J_PER_S:.0f} J evaluations/s: "
          f"{1.0 / per_j / TARGET_J_PER_S:.2f} wall, {1.0 / per_j_cpu / TARGET_J_PER_S:.2f} CPU")
    from _results import write_results  # benchmarks/_results.py
    write_results("bench_gait", ("quantity", "wall", "CPU time"), [
        (f"plan_gait, start + 10 steps + stop ({plan.t.shape[0]} samples) [ms]",
         f"{1e3 * t_plan:.1f}", ""),
        (f"J on the {1e3 * cfg.dt_opt:.0f} ms grid ({cost.t.shape[0]} samples) [ms]",
         f"{1e3 * per_j:.2f}", f"{1e3 * per_j_cpu:.2f}"),
        ("J evaluations per second [1/s]", f"{1.0 / per_j:.0f}", f"{1.0 / per_j_cpu:.0f}"),
        (f"ratio to the target of {TARGET_J_PER_S:.0f}/s", f"{1.0 / per_j / TARGET_J_PER_S:.2f}",
         f"{1.0 / per_j_cpu / TARGET_J_PER_S:.2f}"),
    ], note="One process, one core; plan time is the best of 5, J the mean of 200 evaluations.")


if __name__ == "__main__":
    main()

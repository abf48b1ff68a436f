"""Benchmark of the compiled per-step kernels against their numpy references (one run).

- one 10-joint step of each control law (``step``, compiled, vs ``step_numpy``) on random
  inputs that sometimes saturate, TDE laws with the walking tuning;
- one stabiliser step (``Stabilizer.step`` vs ``step_numpy``) replaying measurements around
  the default walking reference.

Printed: µs per call, fastest of ``--rounds`` blocks, wall-clock | this thread's CPU time,
and the speed-up; first the time the first calls took (numba loads the kernels from its
cache, or compiles them on a fresh machine: then ~30–70 s).

Run: ``python benchmarks/bench_laws.py [--rounds 5] [--n 2000]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np


def _best(fn: Callable[[], None], rounds: int, n: int) -> tuple[float, float]:
    """Fastest (wall, CPU) µs per call of ``fn`` (which makes ``n`` calls)."""
    best_w = best_c = np.inf
    for _ in range(rounds):
        t0, c0 = time.perf_counter(), time.thread_time()
        fn()
        best_w = min(best_w, 1e6 * (time.perf_counter() - t0) / n)
        best_c = min(best_c, 1e6 * (time.thread_time() - c0) / n)
    return best_w, best_c


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--n", type=int, default=2000, help="calls per timed block")
    a = ap.parse_args()
    t0 = time.perf_counter()
    from controller.factory import KINDS, make_controller
    from controller.gait.planner import plan_gait
    from controller.stabilizer.config import StabilizerConfig
    from controller.stabilizer.reference import walking_reference
    from controller.stabilizer.stabilizer import Stabilizer
    from plant_fmu.params import ExoParams

    params = ExoParams()
    ref = walking_reference(plan_gait(None, params), params, StabilizerConfig())
    z = np.zeros(10)
    t1 = time.perf_counter()
    Stabilizer(ref, params, StabilizerConfig(), 1e-3).step(0, ref.q[0], np.zeros(3),
                                                           (1.0, 1.0), (z[:2], z[:2]))
    for law in KINDS:
        make_controller(law, dt=1e-3).step(0.0, z, z, z, z, z, z)
    print(f"imports + planning {t1 - t0:.1f} s; first kernel calls (cache load or compile) "
          f"{time.perf_counter() - t1:.1f} s")
    rng = np.random.default_rng(0)
    n = a.n
    scale = np.array([[0.05], [1.0], [50.0], [0.05], [1.0], [50.0]])
    X = rng.standard_normal((n, 6, 10)) * scale
    print(f"µs per call, fastest of {a.rounds} blocks of {n}: wall | CPU")
    for law in KINDS:
        c = make_controller(law, dt=1e-3, params=params)
        rows = [list(x) for x in X]

        def run(step: Callable[..., np.ndarray], c=c, rows=rows) -> None:
            c.reset()
            for k, r in enumerate(rows):
                step(k * 1e-3, *r)

        fw, fc = _best(lambda c=c, run=run: run(c.step), a.rounds, n)
        nw, nc = _best(lambda c=c, run=run: run(c.step_numpy), a.rounds, n)
        print(f"{law:14s} step {fw:6.1f} | {fc:6.1f}   step_numpy {nw:6.1f} | {nc:6.1f}   "
              f"speed-up {nc / fc:5.1f}x (target: compiled <= 5 µs)")
    st = Stabilizer(ref, params, StabilizerConfig(), 1e-3)
    k0 = 1500
    meas = [(k, ref.q[k] + rng.normal(0.0, 0.01, 10), rng.normal(0.0, 0.02, 3),
             (float(rng.uniform(0, 900)), float(rng.uniform(0, 900))),
             (ref.plan.ankle_right[k, :2].copy(), ref.plan.ankle_left[k, :2].copy()))
            for k in range(k0, k0 + n)]

    def run_stab(step: Callable[..., object]) -> None:
        st.reset()
        for m in meas:
            step(*m)

    fw, fc = _best(lambda: run_stab(st.step), a.rounds, n)
    nw, nc = _best(lambda: run_stab(st.step_numpy), a.rounds, n)
    print(f"{'stabiliser':14s} step {fw:6.1f} | {fc:6.1f}   step_numpy {nw:6.1f} | {nc:6.1f}   "
          f"speed-up {nc / fc:5.1f}x")


if __name__ == "__main__":
    main()

"""Memory probes run in a fresh process (``python -m tests.reliability.memory_probe ...``):
they print one JSON object with resident-set-size (RSS) checkpoints [bytes].

``long FMU STEPS OUT``
    A fixed-base exoskeleton run tracking the planned walk of ``STEPS`` steps to its end,
    RSS sampled every simulated 10 s through the progress callback.
``instances FMU N [isolate]``
    ``N`` complete FMU lifecycles of the plant in one process (archive check and
    extraction, library load, instantiate, initialise, 10 steps, terminate, free, unload),
    RSS after each; with ``isolate`` each lifecycle runs in a child process.

RSS is read from ``/proc/self/status`` (``VmRSS``, Linux).
"""

from __future__ import annotations

import gc
import json
import sys
import time
from collections import Counter
from pathlib import Path

__all__ = ["instance_cycles", "long_run", "rss_bytes"]


def rss_bytes() -> int:
    """Resident set size of this process [bytes] (``VmRSS``)."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) * 1024
    raise OSError("no VmRSS in /proc/self/status")


def long_run(fmu: str, steps: int, out: str) -> dict:
    """Run the fixed-base walk-tracking scenario; RSS every 10 simulated seconds."""
    from orchestrator.exo.scenario import load_scenario, run_scenario, write_outputs

    scenario = load_scenario(None, {"plant": {"fmu": fmu, "base": "fixed"},
                                    "gait": {"steps": steps},
                                    "output": {"dir": out, "figures": False}})
    checkpoints: list[tuple[float, int, int]] = []  # (t [s], done steps, RSS [bytes])
    h = scenario.master.step
    every = round(10.0 / h)

    def progress(done: int, total: int) -> None:
        if done % every == 0:
            checkpoints.append((done * h, done, rss_bytes()))

    rss_before = rss_bytes()
    wall0 = time.perf_counter()
    sr = run_scenario(scenario, progress=progress)
    wall = time.perf_counter() - wall0
    rss_after_run = rss_bytes()
    write_outputs(sr)
    rec = sr.result.records
    return {"status": sr.summary["status"], "reason": sr.result.reason,
            "sim_time_s": float(rec["time"][-1]), "rows": len(rec),
            "row_bytes": 8 * len(rec.dtype.names),  # the master's float64 row buffer
            "wall_s": wall, "rss_before_build": rss_before, "rss_after_run": rss_after_run,
            "checkpoints": checkpoints}


def instance_cycles(fmu: str, n: int, isolate: bool = False) -> dict:
    """``n`` complete lifecycles of the plant FMU in a process that imported what an
    ``exocosim`` process imports (the command line and every command); RSS after each
    [bytes]. The native memory a lifecycle leaves behind depends on what the host process
    imported before (docs/reliability.md, "Long runs and memory"), so the probe measures the
    process users run."""
    import orchestrator.cli
    from orchestrator.cosim.single_fmu import simulate_single_fmu

    orchestrator.cli.build_parser()

    rss = []
    wall0 = time.perf_counter()
    for _ in range(n):
        r = simulate_single_fmu(fmu, stop_time=0.01, step=1e-3, record=["q[*]"],
                                isolate=isolate)
        if r.status != "completed":
            raise RuntimeError(r.reason)
        rss.append(rss_bytes())
    wall = time.perf_counter() - wall0
    gc.collect()
    alive = Counter(type(o).__name__ for o in gc.get_objects())
    return {"rss": rss, "wall_s": wall,
            "alive": {k: alive[k] for k in ("ExoPlantSlave", "ExoPlant")},
            "slave_classes": sum(isinstance(o, type) and o.__name__ == "ExoPlantSlave"
                                 for o in gc.get_objects()),
            "stale_sys_path": sum("exocosim-fmu-" in p for p in sys.path)}


def main(argv: list[str]) -> int:
    """Command line of the probe; prints the JSON result."""
    if argv[0] == "long":
        result = long_run(argv[1], int(argv[2]), argv[3])
    elif argv[0] == "instances":
        result = instance_cycles(argv[1], int(argv[2]), isolate=argv[3:4] == ["isolate"])
    else:
        raise SystemExit(f"unknown probe {argv[0]!r}")
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    from orchestrator.cli import exit_now

    # like the exocosim command: no interpreter teardown, where pythonfmu 0.7's destructor
    # can abort a process that has loaded the plant (docs/reliability.md)
    exit_now(main(sys.argv[1:]))

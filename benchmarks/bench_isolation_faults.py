"""Each fault of ``CrashAt.fmu`` through the real CLI: the line, exit status, time to end.

Builds ``tests/reliability/fmus/crash_at.c`` with gcc (as the reliability tests do), then
runs ``python -m orchestrator.cli run`` on the two-joint scenario of the tests (h = 1 ms,
1 s, fault at t = 0.3 s) once per fault, and prints one JSON line per run: exit status,
wall time from start to exit [s], the stderr line, ``status`` and the number of rows kept.
Run on demand::

    python benchmarks/bench_isolation_faults.py [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["main"]

REPO = Path(__file__).resolve().parents[1]
CASES = (  # fault parameter, extra [plant] lines, step_timeout [s], CLI options
    (None, "", 3.0, ()),
    ("segfault_at", "", 3.0, ()),
    ("exit_at", "", 3.0, ()),
    ("hang_at", "", 3.0, ()),
    ("alloc_at", "memory_limit_mb = 512", 3.0, ()),
    ("hang_at", "cpu_limit_s = 3", 0.0, ()),
    ("exit_at", "", 3.0, ("--no-isolate",)),
)


def main(argv: list[str] | None = None) -> int:
    """Run every case; print (and optionally write) one record per case."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--json", type=Path, default=None)
    args = p.parse_args(argv)
    sys.path.insert(0, str(REPO))
    from tests.orchestrator.conftest import write_two_joint_scenario
    from tests.reliability.conftest import _build_c_fmu, _crash_at_xml

    root = Path(tempfile.mkdtemp(prefix="bench-faults-"))
    fmu = _build_c_fmu(root, "crash_at.c", "CrashAt", _crash_at_xml())
    records = []
    for i, (fault, plant, timeout, options) in enumerate(CASES):
        work = root / f"case{i}"
        work.mkdir()
        extra = (f"parameters = {{ {fault} = 0.3 }}\n" if fault else "") + plant
        toml = write_two_joint_scenario(work, fmu, extra=extra, master=(
            f"step = 0.001\nstop_time = 1.0\nstep_timeout = {timeout}"))
        t0 = time.monotonic()
        proc = subprocess.run([sys.executable, "-m", "orchestrator.cli", "run", "--config",
                               str(toml), "--out", str(work / "out"), *options],
                              cwd=work, capture_output=True, text=True, check=False)
        took = time.monotonic() - t0
        summary = work / "out" / "summary.json"
        csv = work / "out" / "results.csv"
        rec = {"fault": fault, "plant": plant, "step_timeout": timeout,
               "options": list(options), "exit": proc.returncode, "took_s": round(took, 2),
               "stderr": proc.stderr.strip(),
               "status": json.loads(summary.read_text())["status"] if summary.exists()
               else None,
               "rows": csv.read_text().count("\n") - 1 if csv.exists() else None}
        print(json.dumps(rec))
        records.append(rec)
    if args.json is not None:
        import os
        args.json.write_text(json.dumps({"benchmark": "benchmarks/bench_isolation_faults.py",
                                         "load_average": list(os.getloadavg()),
                                         "runs": records}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

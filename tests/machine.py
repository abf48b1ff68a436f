"""What the numbers of this run depend on: CPU, numpy's BLAS kernel, numba's target.

``python3 -m tests.machine`` prints one line (``.ci/run`` does, at the top); with
``--other-kernel`` it prints the name of a second OpenBLAS kernel this CPU can run (for a
run of the tests under it). Results of a chaotic walk differ in their last digits from one
such line to another (docs/development.md, "Tests that hold on any CPU").
"""

from __future__ import annotations

import os
import platform
import sys

__all__ = ["blas", "cpu", "numba_target", "other_kernel"]


def cpu() -> str:
    """The CPU's model name (``/proc/cpuinfo``; ``platform.processor()`` elsewhere)."""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def blas() -> str:
    """numpy's BLAS as ``"openblas Haswell 0.3.31"`` (threadpoolctl)."""
    import numpy  # noqa: F401  (loads the BLAS library threadpoolctl inspects)
    from threadpoolctl import threadpool_info

    libs = [i for i in threadpool_info() if i.get("user_api") == "blas"]
    if not libs:
        return "unknown"
    i = libs[0]
    return f"{i.get('internal_api')} {i.get('architecture')} {i.get('version')}"


def numba_target() -> str:
    """The CPU numba compiles for (``NUMBA_CPU_NAME`` or the host's)."""
    from llvmlite import binding

    name = os.environ.get("NUMBA_CPU_NAME")
    return f"{name} (NUMBA_CPU_NAME)" if name else f"host ({binding.get_host_cpu_name()})"


def other_kernel() -> str:
    """An OpenBLAS kernel other than the running one that this CPU can run: SkylakeX where
    the CPU has AVX-512, Haswell where it runs SkylakeX, else Sandybridge (AVX)."""
    name = blas().split()
    running = name[1] if len(name) > 1 else ""
    flags = ""
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            flags = next((line for line in f if line.startswith("flags")), "")
    except OSError:
        pass
    if running.lower() != "skylakex" and " avx512f" in flags and " avx512vl" in flags:
        return "SkylakeX"
    if running.lower() != "haswell" and " avx2" in flags:
        return "Haswell"
    return "Sandybridge"


def main(argv: list[str]) -> int:
    if argv[1:] == ["--other-kernel"]:
        print(other_kernel())
        return 0
    core = os.environ.get("OPENBLAS_CORETYPE")
    how = f"OPENBLAS_CORETYPE={core} from the environment" if core else "auto-detected"
    print(f"machine: CPU {cpu()}; BLAS {blas()} ({how}); numba target {numba_target()}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

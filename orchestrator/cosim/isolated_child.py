"""The child process of an isolated FMU: loads it with :class:`FMUComponent` and serves calls.

Started by :class:`orchestrator.cosim.isolated.IsolatedFMUComponent` as
``python -m orchestrator.cosim.isolated_child ARGS`` in a fresh temporary working directory
(also its ``TMPDIR``). Before loading the FMU it asks the kernel to kill it when the parent
dies (``PR_SET_PDEATHSIG``), ignores SIGINT/SIGTERM (the parent decides when it ends) and
applies the address-space and CPU-time limits (``setrlimit``). Then it answers one frame per
request (see :mod:`orchestrator.cosim.isolated_wire`) until ``free`` or until the parent's
pipe closes.
"""

from __future__ import annotations

import argparse
import ctypes
import os
import pickle
import resource
import signal
import sys
from collections.abc import Sequence

import numpy as np

from orchestrator.cosim import isolated_wire as wire
from orchestrator.cosim.errors import ComponentError
from orchestrator.cosim.fmu_component import FMUComponent

__all__ = ["main"]

_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    try:
        ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    except (OSError, AttributeError):
        pass
    if os.getppid() != parent:  # the parent died before the request took effect
        os._exit(1)


def _limit(memory_mb: float, cpu_s: float) -> None:
    if memory_mb > 0:
        n = int(memory_mb * 2**20)
        resource.setrlimit(resource.RLIMIT_AS, (n, n))
    if cpu_s > 0:
        soft = max(1, int(cpu_s + 0.999))
        resource.setrlimit(resource.RLIMIT_CPU, (soft, soft + 1))


def _portable(exc: BaseException, name: str) -> BaseException:
    """``exc`` if it survives pickling, else a :class:`ComponentError` with its text."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001 (any pickling failure)
        return ComponentError(name, f"{type(exc).__name__}: {exc}")


class _Server:
    def __init__(self, comp: FMUComponent, fd_in: int, fd_out: int,
                 block: wire.SharedBlock, transport: str) -> None:
        self.comp = comp
        self.reader = wire.FrameReader(fd_in)
        self.out = fd_out
        self.block = block
        self.shm = transport == "shm"
        self.u_shm = self.y_shm = np.zeros(0)

    def phase(self, name: str) -> None:
        self.block.phase[0] = wire.PHASE[name]

    def control(self, op: str, args: tuple) -> object:
        c = self.comp
        self.phase(wire.CONTROL_CALLS.get(op, ""))
        if op == "bind":
            c.bind(*args)
            if self.shm:
                self.u_shm, self.y_shm = self.block.views(len(c.u), len(c.y))
            return None
        if op == "set_inputs":  # start values of bound inputs computed by bind
            return c.u.copy()
        if op == "read_outputs":
            c.read_outputs()
            return c.y.copy()
        return getattr(c, op)(*args)

    def step(self, payload: memoryview) -> bytes:
        flags, t, h = wire.STEP_REQ.unpack_from(payload)
        c = self.comp
        if flags & wire.SET:
            if self.shm:
                c.u[:] = self.u_shm
            else:
                c.u[:] = np.frombuffer(payload, dtype=np.float64, offset=wire.STEP_REQ.size)
            self.phase("fmi2Set* (inputs)")
            c.write_inputs()
        ok = True
        if flags & wire.STEP:
            self.phase("fmi2DoStep")
            ok = c.do_step(t, h)
        if not ok:
            return b"\x01"
        if flags & wire.GET:
            self.phase("fmi2Get* (outputs)")
            c.read_outputs()
            if self.shm:
                self.y_shm[:] = c.y
            else:
                return b"\x00" + c.y.tobytes()
        return b"\x00"

    def serve(self) -> None:
        while True:
            try:
                kind, payload = self.reader.read()
            except EOFError:  # the parent has gone
                return
            op = ""
            try:
                if kind == wire.KIND_STEP:
                    reply = self.step(payload)
                    self.phase("")
                    wire.send_frame(self.out, wire.KIND_Y, reply)
                    continue
                op, args = pickle.loads(payload)
                result = self.control(op, args)
                self.phase("")
                wire.send_pickle(self.out, wire.KIND_RESULT, result)
            except Exception as exc:  # noqa: BLE001 (every failure goes back to the parent)
                self.phase("")
                wire.send_pickle(self.out, wire.KIND_ERROR, _portable(exc, self.comp.name))
            if op == "free":
                return


def main(argv: Sequence[str] | None = None) -> int:
    """Run the child: load the FMU, answer requests; the exit status is 0 after ``free``."""
    p = argparse.ArgumentParser(prog="isolated_child")
    p.add_argument("--name", required=True)
    p.add_argument("--fmu", required=True)
    p.add_argument("--fd-in", type=int, required=True)
    p.add_argument("--fd-out", type=int, required=True)
    p.add_argument("--fd-shm", type=int, required=True)
    p.add_argument("--shm-size", type=int, required=True)
    p.add_argument("--transport", choices=wire.TRANSPORTS, required=True)
    p.add_argument("--parent", type=int, required=True)
    p.add_argument("--memory-mb", type=float, default=0.0)
    p.add_argument("--cpu-s", type=float, default=0.0)
    a = p.parse_args(argv)
    _die_with_parent(a.parent)
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, signal.SIG_IGN)
    block = wire.SharedBlock(a.fd_shm, a.shm_size)
    block.phase[0] = wire.PHASE["loading the FMU (fmi2Instantiate not yet called)"]
    _limit(a.memory_mb, a.cpu_s)
    try:
        comp = FMUComponent(a.name, a.fmu)
    except Exception as exc:  # noqa: BLE001 (sent to the parent, which raises it)
        block.phase[0] = 0
        wire.send_pickle(a.fd_out, wire.KIND_ERROR, _portable(exc, a.name))
        return 0
    block.phase[0] = 0
    wire.send_pickle(a.fd_out, wire.KIND_RESULT, os.getpid())
    try:
        _Server(comp, a.fd_in, a.fd_out, block, a.transport).serve()
    finally:
        comp.free()
    return 0


if __name__ == "__main__":
    sys.stdout.flush()
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    # skip interpreter teardown: unloading FMU libraries at exit has crashed hosts before
    os._exit(code)

"""The wire between an isolated FMU's proxy and its child process: frames on two pipes.

A frame is ``<u32 length><kind byte><payload>``. Control calls (bind, setup, start values,
initialise, terminate, free) are pickled; the per-step call is a fixed binary record: one
request and one reply per communication step.

Two transports move the values of a step:

* ``"pipe"``: the inputs ``u`` follow the step request, the outputs ``y`` follow the reply.
* ``"shm"``: ``u`` and ``y`` live in a shared ``memfd`` mapping (zero copies in the parent:
  the proxy's ``u`` and ``y`` *are* views of it); the pipes carry only the 18-byte request
  and the 2-byte reply, which also wake the other side.

Either way the child writes the FMI call it is about to make into the first word of the
shared mapping (:data:`CALLS`), so that the parent can name the call a crash happened in.
"""

from __future__ import annotations

import mmap
import os
import pickle
import struct
from typing import Any

import numpy as np

__all__ = [
    "CALLS",
    "CONTROL_CALLS",
    "GET",
    "HEADER",
    "SET",
    "STEP",
    "TRANSPORTS",
    "FrameReader",
    "SharedBlock",
    "send_frame",
    "send_pickle",
]

TRANSPORTS = ("shm", "pipe")
CALLS = ("", "loading the FMU (fmi2Instantiate not yet called)",
         "fmi2Instantiate/fmi2SetupExperiment", "fmi2Set* (start values)",
         "fmi2EnterInitializationMode/fmi2ExitInitializationMode", "fmi2Set* (inputs)",
         "fmi2DoStep", "fmi2Get* (outputs)", "fmi2Terminate", "fmi2FreeInstance")
"""FMI call names by the phase code the child writes before making the call."""
PHASE = {name: i for i, name in enumerate(CALLS)}
CONTROL_CALLS = {"setup": "fmi2Instantiate/fmi2SetupExperiment",
                 "set_start": "fmi2Set* (start values)",
                 "initialize": "fmi2EnterInitializationMode/fmi2ExitInitializationMode",
                 "terminate": "fmi2Terminate", "free": "fmi2FreeInstance",
                 "read_outputs": "fmi2Get* (outputs)"}
"""The FMI calls each control request makes (requests not listed make none)."""
SET, STEP, GET = 1, 2, 4  # flags of a step request
HEADER = struct.Struct("<IB")  # frame length (kind + payload), kind
STEP_REQ = struct.Struct("<Bdd")  # flags, t [s], h [s]
KIND_CALL, KIND_STEP, KIND_RESULT, KIND_ERROR, KIND_Y = b"C"[0], b"S"[0], b"R"[0], b"E"[0], \
    b"Y"[0]
_VALUES_OFFSET = 64  # [bytes] u, then y, after the phase word


def send_frame(fd: int, kind: int, payload: bytes | memoryview = b"") -> None:
    """Write one frame (a single ``write`` for frames up to the pipe buffer)."""
    data = HEADER.pack(len(payload) + 1, kind) + bytes(payload)
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def send_pickle(fd: int, kind: int, obj: Any) -> None:
    """Write ``obj`` pickled as one frame."""
    send_frame(fd, kind, pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL))


class FrameReader:
    """Reads whole frames from a pipe; ``EOFError`` when the writer has gone."""

    def __init__(self, fd: int) -> None:
        self.fd = fd
        self._buf = bytearray()

    def pending(self) -> bool:
        """Whether a complete frame is already buffered (no read needed)."""
        if len(self._buf) < HEADER.size:
            return False
        return len(self._buf) >= 4 + HEADER.unpack_from(self._buf)[0]

    def read(self) -> tuple[int, memoryview]:
        """Block until one frame is complete; return ``(kind, payload)``."""
        while not self.pending():
            chunk = os.read(self.fd, 1 << 16)
            if not chunk:
                raise EOFError("the other end of the pipe is closed")
            self._buf += chunk
        n, kind = HEADER.unpack_from(self._buf)
        payload = bytes(self._buf[HEADER.size:4 + n])
        del self._buf[:4 + n]
        return kind, memoryview(payload)


class SharedBlock:
    """The shared ``memfd`` mapping: the phase word, then ``u`` and ``y`` (float64).

    Parameters
    ----------
    fd : int
        A ``memfd`` (or any file) of at least :func:`size_for` bytes.
    size : int
        Its size [bytes].
    """

    def __init__(self, fd: int, size: int) -> None:
        self.map = mmap.mmap(fd, size)
        self.phase = np.frombuffer(self.map, dtype=np.int32, count=1)
        self.size = size

    @staticmethod
    def size_for(n_values: int) -> int:
        """Bytes for the phase word and ``n_values`` float64 values, whole pages."""
        need = _VALUES_OFFSET + 8 * max(n_values, 1)
        return -(-need // mmap.PAGESIZE) * mmap.PAGESIZE

    def views(self, n_u: int, n_y: int) -> tuple[np.ndarray, np.ndarray]:
        """``(u, y)`` float64 views of the mapping."""
        u = np.frombuffer(self.map, dtype=np.float64, count=n_u, offset=_VALUES_OFFSET)
        y = np.frombuffer(self.map, dtype=np.float64, count=n_y,
                          offset=_VALUES_OFFSET + 8 * n_u)
        return u, y

    def close(self) -> None:
        """Unmap (views must be dropped first)."""
        self.phase = np.zeros(1, dtype=np.int32)
        try:
            self.map.close()
        except BufferError:  # a numpy view still exists: the GC unmaps it later
            pass

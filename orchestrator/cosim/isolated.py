"""An FMU in a child process, behind the master's component protocol (a proxy).

:class:`IsolatedFMUComponent` checks the archive and reads the model description in this
process (:func:`~orchestrator.cosim.fmu_archive.extract_fmu`), then starts
``python -m orchestrator.cosim.isolated_child``, which loads the FMU with
:class:`~orchestrator.cosim.fmu_component.FMUComponent` and makes every FMI call. One
request and one reply cross per communication step (:mod:`.isolated_wire`).

What this adds over the in-process component:

* the child **dying** (segfault, ``_exit``, abort, the OOM killer, a resource limit) ends
  the run with :class:`~orchestrator.cosim.errors.FMUProcessError` naming the component,
  the FMI call and the time; the master then records the rows so far as for any error;
* every FMI call has a **time limit** (``step_timeout`` [s]); past it the child's process
  group is killed (SIGKILL) and the call raises the same error;
* the child runs with an **address-space and a CPU-time limit** (``setrlimit``) in a fresh
  temporary working directory (also its ``TMPDIR``), removed by :meth:`free`; it is started
  in its own session (no Ctrl-C from the terminal) and dies with its parent
  (``PR_SET_PDEATHSIG``).

It is *not* a sandbox: the child runs as the same user, sees the same file system and
network. Errors the FMU reports (``fmi2Error`` …) come back as the same exceptions as in
process.
"""

from __future__ import annotations

import os
import pickle
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time as _time
import weakref
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from confcheck import ConfigError
from orchestrator.cosim import isolated_wire as wire
from orchestrator.cosim.errors import PROCESS_DIED, ComponentError, FMUProcessError
from orchestrator.cosim.fmu_archive import extract_fmu
from orchestrator.cosim.fmu_layout import layout
from orchestrator.cosim.variables import Variable

__all__ = ["ChildLimits", "IsolatedFMUComponent", "fmi3_call"]

_START_TIMEOUT = 60.0  # [s] loading the FMU in the child (imports, extraction, dlopen)
_EXIT_WAIT = 5.0  # [s] for the child to exit after fmi2FreeInstance


@dataclass(frozen=True, kw_only=True)
class ChildLimits:
    """Resource limits of an isolated FMU's process (0 = none).

    Parameters
    ----------
    memory_mb : float
        Address-space limit ``RLIMIT_AS`` [MiB] of the whole child (interpreter, numpy,
        fmpy and the FMU). Allocation beyond it fails inside the FMU.
    cpu_s : float
        CPU-time limit ``RLIMIT_CPU`` [s] (rounded up to whole seconds); the kernel sends
        SIGXCPU when it is used up, which kills the child.
    keys : mapping of str to str, optional
        The caller's configuration key of ``memory_mb``, ``cpu_s`` and of the component's
        ``step_timeout`` (``{"cpu_s": "plant.cpu_limit_s"}``), named by :class:`ConfigError`;
        its last dotted part names the limit in run-time messages. A name not in it stands
        for itself.
    """

    memory_mb: float = 0.0
    cpu_s: float = 0.0
    keys: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        for name, v in (("memory_mb", self.memory_mb), ("cpu_s", self.cpu_s)):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0 \
                    or v == float("inf"):
                raise ConfigError(self.key(name), f"must be a finite number >= 0, got {v!r}")

    def key(self, name: str) -> str:
        """The caller's key of ``name`` (``memory_mb``, ``cpu_s``, ``step_timeout``)."""
        return self.keys.get(name, name)

    def label(self, name: str) -> str:
        """The limit's name in a run-time message: the last part of :meth:`key`."""
        return self.key(name).rsplit(".", 1)[-1]


def fmi3_call(label: str) -> str:
    """A call label of :mod:`~orchestrator.cosim.isolated_wire` in FMI 3 names
    (``fmi2DoStep`` → ``fmi3DoStep``; FMI 3 sets up the experiment in Initialization Mode)."""
    return (label.replace("fmi2Instantiate/fmi2SetupExperiment", "fmi3InstantiateCoSimulation")
            .replace("fmi2Instantiate", "fmi3InstantiateCoSimulation")
            .replace("fmi2", "fmi3"))


def _reap(proc: subprocess.Popen[bytes], directory: str) -> None:
    """Kill the child's process group if it is still there, wait for it, delete its files."""
    if proc.returncode is None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        proc.wait()
    shutil.rmtree(directory, ignore_errors=True)


class IsolatedFMUComponent:
    """A co-simulation FMU run in a child process (same protocol as ``FMUComponent``).

    Parameters
    ----------
    name : str
        Instance name (also used in every error message).
    path : str or os.PathLike
        The ``.fmu`` archive.
    limits : ChildLimits, optional
        Memory and CPU-time limits of the child (default none).
    step_timeout : float
        Longest wait for any FMI call [s]; 0 = no limit.
    transport : {"shm", "pipe"}
        How the values of a step cross (see :mod:`.isolated_wire`).

    Raises
    ------
    orchestrator.cosim.fmu_archive.FMUArchiveError
        The file is not a safe FMI 2.0 or 3.0 Co-Simulation FMU for this platform.
    ComponentError
        The FMU cannot be loaded (also :class:`FMUProcessError`: the child died loading it).
    """

    in_process = False

    def __init__(self, name: str, path: str | os.PathLike[str], *,
                 limits: ChildLimits | None = None, step_timeout: float = 60.0,
                 transport: str = "shm") -> None:
        if transport not in wire.TRANSPORTS:
            raise ConfigError("transport", f"{transport!r} is not one of {wire.TRANSPORTS}")
        self.limits = limits if limits is not None else ChildLimits()
        if isinstance(step_timeout, bool) or not isinstance(step_timeout, (int, float)) \
                or not step_timeout >= 0:
            raise ConfigError(self.limits.key("step_timeout"),
                              f"must be >= 0 s, got {step_timeout!r}")
        self.name = name
        self.path = Path(path)
        self.step_timeout = float(step_timeout)
        self.transport = transport
        self.time: float | None = None  # [s] time of the FMI call in progress
        self.u = np.zeros(0)
        self.y = np.zeros(0)
        self._proc: subprocess.Popen[bytes] | None = None
        self._state = "starting"  # → ready → busy (a call in flight) → dead / freed
        self._pending_set = False
        self._fresh = False
        self._shm = transport == "shm"
        self._block: wire.SharedBlock | None = None
        self._dir = tempfile.mkdtemp(prefix="exocosim-fmu-")
        try:
            if not self.path.is_file():
                raise ComponentError(name, f"FMU file {str(self.path)!r} does not exist")
            md_dir = Path(self._dir, "md")
            md_dir.mkdir(mode=0o700)
            self.model_description = extract_fmu(self.path, md_dir)
            shutil.rmtree(md_dir)
            self._vars = layout(self.model_description)[0]
            self._spawn()
        except BaseException:
            self._kill_and_clean()
            raise

    # ------------------------------------------------------------------ process
    def _spawn(self) -> None:
        work = Path(self._dir, "work")
        work.mkdir(mode=0o700)
        size = wire.SharedBlock.size_for(2 * len(self._vars))
        shm_fd = os.memfd_create(f"exocosim-{self.name}", os.MFD_CLOEXEC)
        os.ftruncate(shm_fd, size)
        self._block = wire.SharedBlock(shm_fd, size)
        req_r, req_w = os.pipe()
        rep_r, rep_w = os.pipe()
        self._log = open(work.parent / "child.log", "wb")  # noqa: SIM115 (closed in free)
        env = {**os.environ, "TMPDIR": str(work)}
        repo = str(Path(__file__).resolve().parents[2])
        env["PYTHONPATH"] = os.pathsep.join(
            [repo] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
        args = [sys.executable, "-m", "orchestrator.cosim.isolated_child",
                "--name", self.name, "--fmu", str(self.path.resolve()),
                "--fd-in", str(req_r), "--fd-out", str(rep_w), "--fd-shm", str(shm_fd),
                "--shm-size", str(size), "--transport", self.transport,
                "--parent", str(os.getpid()),
                "--memory-mb", repr(float(self.limits.memory_mb)),
                "--cpu-s", repr(float(self.limits.cpu_s))]
        try:
            self._proc = subprocess.Popen(args, cwd=work, env=env, stdin=subprocess.DEVNULL,
                                          stdout=self._log, stderr=self._log,
                                          pass_fds=(req_r, rep_w, shm_fd),
                                          start_new_session=True)
        finally:
            for fd in (req_r, rep_w, shm_fd):
                os.close(fd)
        self._req = req_w
        self._rep = rep_r
        self._reader = wire.FrameReader(rep_r)
        self._poll = select.poll()
        self._poll.register(rep_r, select.POLLIN)
        self._finalizer = weakref.finalize(self, _reap, self._proc, self._dir)
        self._state = "busy"
        pid = self._reply("loading the FMU (fmi2Instantiate not yet called)",
                          timeout=max(self.step_timeout, _START_TIMEOUT))
        self._state = "ready"
        self.child_pid = int(pid)  # type: ignore[call-overload]

    def _fail(self, function: str, cause: str) -> FMUProcessError:
        """Kill the child, mark it dead and build the error of ``function`` (named in the
        FMU's FMI version: :func:`fmi3_call`)."""
        self._state = "dead"
        self._kill()
        if str(self.model_description.fmiVersion).startswith("3"):
            function = fmi3_call(function)
        return FMUProcessError(self.name, function, self.time, cause)

    def _kill(self) -> None:
        proc = self._proc
        if proc is not None and proc.returncode is None:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
            proc.wait()

    def _death_cause(self) -> str:
        proc = self._proc
        assert proc is not None
        try:
            code = proc.wait(timeout=_EXIT_WAIT)
        except subprocess.TimeoutExpired:  # pipe closed but still running: end it
            self._kill()
            code = proc.returncode
        if code < 0:
            try:
                sig = signal.Signals(-code).name
            except ValueError:
                sig = f"signal {-code}"
            cause = f"{PROCESS_DIED}was killed by {sig}"
        else:
            cause = f"{PROCESS_DIED}exited with status {code}"
        hint = self._limit_hint(code)
        last = self._last_log_line()
        return cause + hint + (f" (its last output: {last})" if last else "")

    def _limit_hint(self, code: int) -> str:
        lim = self.limits
        if code == -signal.SIGXCPU and lim.cpu_s:
            return f": CPU-time limit {lim.label('cpu_s')} = {lim.cpu_s:g} s reached"
        if code == -signal.SIGABRT and lim.memory_mb:
            return (f" (with {lim.label('memory_mb')} = {lim.memory_mb:g}: an allocation may have "
                    "failed)")
        if code == -signal.SIGKILL:
            return " (not by exocosim: the kernel's OOM killer or another process)"
        return ""

    def _last_log_line(self) -> str:
        try:
            self._log.flush()
            with open(Path(self._dir, "child.log"), "rb") as f:
                f.seek(max(0, os.fstat(f.fileno()).st_size - 2000))
                lines = f.read().decode("utf-8", "replace").strip().splitlines()
        except (OSError, ValueError):
            return ""
        return lines[-1].strip()[:300] if lines else ""

    def _reply(self, function: str, *, timeout: float | None = None) -> object:
        """Wait for the answer to the request in flight; return the result or raise."""
        limit = self.step_timeout if timeout is None else timeout
        try:
            if not self._reader.pending():
                if limit > 0:
                    deadline = _time.monotonic() + limit
                    while not self._poll.poll(max(0.0, deadline - _time.monotonic()) * 1e3):
                        if _time.monotonic() >= deadline:
                            raise self._fail(function, f"no answer within "
                                             f"{self.limits.label('step_timeout')} = "
                                             f"{limit:g} s; the FMU's process was killed")
                kind, payload = self._reader.read()
            else:
                kind, payload = self._reader.read()
        except EOFError:
            cause = self._death_cause()
            raise self._fail(function, cause) from None
        except BaseException:
            if self._state != "dead":  # KeyboardInterrupt while waiting: the call is lost
                self._state = "dead"
                self._kill()
            raise
        self._state = "ready"
        if kind == wire.KIND_Y:
            return payload
        obj = pickle.loads(payload)
        if kind == wire.KIND_ERROR:
            raise obj
        return obj

    def _call(self, op: str, *args: object) -> object:
        if self._state != "ready":
            raise ComponentError(self.name, f"cannot call {op}: the FMU's process is "
                                            f"{self._state}", time=self.time)
        self._state = "busy"
        phase = wire.CONTROL_CALLS.get(op, op)
        try:
            wire.send_pickle(self._req, wire.KIND_CALL, (op, args))
        except (BrokenPipeError, OSError):
            raise self._fail(phase, self._death_cause()) from None
        return self._reply(phase)

    def _step_call(self, flags: int, t: float, h: float) -> bool:
        if self._state != "ready":
            raise ComponentError(self.name, f"cannot step: the FMU's process is "
                                            f"{self._state}", time=self.time)
        self._state = "busy"
        head = wire.STEP_REQ.pack(flags, t, h)
        payload = head if self._shm or not flags & wire.SET else head + self.u.tobytes()
        try:
            wire.send_frame(self._req, wire.KIND_STEP, payload)
        except (BrokenPipeError, OSError):
            raise self._fail(self._flag_call(flags), self._death_cause()) from None
        reply = self._reply(self._flag_call(flags))
        if reply[0] == 1:  # type: ignore[index]
            return False
        if flags & wire.GET and not self._shm:
            self.y[:] = np.frombuffer(reply, dtype=np.float64, offset=1)  # type: ignore
        return True

    def _flag_call(self, flags: int) -> str:
        """The FMI call the child was in, from its phase word (else the request's main one)."""
        code = int(self._block.phase[0]) if self._block is not None else 0
        if code:
            return wire.CALLS[code]
        return "fmi2DoStep" if flags & wire.STEP else (
            "fmi2Set* (inputs)" if flags & wire.SET else "fmi2Get* (outputs)")

    @property
    def end_reason(self) -> str | None:
        """Why ``do_step`` returned ``False``, in FMI 3 words for an FMI 3 FMU (the child
        does not send the flags); None for FMI 2 (always a discard)."""
        if str(self.model_description.fmiVersion).startswith("3"):
            return "fmi3DoStep returned fmi3Discard or asked to terminate the simulation"
        return None

    # ------------------------------------------------------------------ protocol
    @property
    def variables(self) -> Mapping[str, Variable]:
        """All model variables by name."""
        return self._vars

    def bind(self, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        """Bind in the child; ``u``/``y`` are views of the shared block (``shm``) or arrays."""
        self._call("bind", list(inputs), list(outputs))
        if self._shm and self._block is not None:
            self.u, self.y = self._block.views(len(inputs), len(outputs))
        else:
            self.u, self.y = np.zeros(len(inputs)), np.zeros(len(outputs))
        self.u[:] = self._call("set_inputs")  # the start values the child's bind set
        self._pending_set = False
        self._fresh = False

    def setup(self, t0: float, t_stop: float | None) -> None:
        """``fmi2Instantiate`` and ``fmi2SetupExperiment`` in the child (start ``t0`` [s])."""
        self.time = None
        self._call("setup", t0, t_stop)
        self.time = t0

    def set_start(self, values: Mapping[str, object]) -> None:
        """Set parameters and start values by name (converted in the child)."""
        self._call("set_start", dict(values))

    def initialize(self) -> None:
        """Enter and exit initialisation mode."""
        self._call("initialize")

    def write_inputs(self) -> None:
        """Note that ``u`` changed; it is sent with the next step or read."""
        self._pending_set = True

    def do_step(self, t: float, h: float) -> bool:
        """Send the inputs, ``fmi2DoStep(t, h)`` and read the outputs: one round trip."""
        self.time = t
        flags = wire.STEP | wire.GET | (wire.SET if self._pending_set else 0)
        self._pending_set = False
        ok = self._step_call(flags, t, h)
        self._fresh = ok
        return ok

    def read_outputs(self) -> None:
        """``y`` already holds the outputs after :meth:`do_step`; otherwise ask the child."""
        if self._fresh:
            self._fresh = False
            return
        flags = wire.GET | (wire.SET if self._pending_set else 0)
        self._pending_set = False
        if flags & wire.SET:
            self._step_call(flags, self.time or 0.0, 0.0)
        else:
            self.y[:] = self._call("read_outputs")

    def terminate(self) -> None:
        """``fmi2Terminate`` in the child (the child skips it where FMI forbids it)."""
        if self._state == "ready":
            self._call("terminate")

    def free(self) -> None:
        """``fmi2FreeInstance`` in the child, then end it (killed if it does not exit), reap
        it and delete its working directory; safe to call more than once."""
        if self._state in ("freed",):
            return
        try:
            if self._state == "ready":
                self._call("free")
                self._wait_exit()
        finally:
            self._kill_and_clean()

    def _wait_exit(self) -> None:
        proc = self._proc
        if proc is None:
            return
        try:
            proc.wait(timeout=_EXIT_WAIT)
        except subprocess.TimeoutExpired:
            pass

    def _kill_and_clean(self) -> None:
        self._state = "freed"
        self._kill()
        for fd in ("_req", "_rep"):
            n = getattr(self, fd, None)
            if n is not None:
                try:
                    os.close(n)
                except OSError:
                    pass
                setattr(self, fd, None)
        self.u = np.zeros(0)
        self.y = np.zeros(0)
        block = getattr(self, "_block", None)
        if block is not None:
            block.close()
        log = getattr(self, "_log", None)
        if log is not None:
            log.close()
        shutil.rmtree(self._dir, ignore_errors=True)
        fin = getattr(self, "_finalizer", None)
        if fin is not None:
            fin.detach()

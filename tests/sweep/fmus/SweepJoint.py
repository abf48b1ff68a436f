"""Test FMU of the sweep tests: one torque-driven gravity pendulum that can fail or crash.

I·q̈ = τ − b·q̇ − mgl·sin(q), semi-implicit Euler on exact sub-steps of at most 1e-4 s;
``ddq[1]`` is the mean acceleration over the last communication step.
``fail_at`` [s] ≥ 0: doStep raises (fmi2Error) from then on.
``crash_at`` [s] ≥ 0: doStep ends the whole host process with ``os._exit(3)`` (a real crash
of the Dask worker), but only if it can remove the file ``crash_flag`` (atomic, so exactly
one run crashes per flag file and a rerun completes).
``segfault_at`` [s] ≥ 0: doStep kills its host process with SIGSEGV, on every run.
``step_wall_s`` [s] > 0: each doStep also sleeps that long (a run that takes wall time).
``mark_file``: at the first doStep, the process id is written to this file if it does not
exist yet (exclusive create: only the first run to start writes it).
"""

import math
import os
import signal
import time

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real, String


class SweepJoint(Fmi2Slave):
    description = "one torque-driven pendulum that can fail or crash (exocosim sweep test)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.I = 1.0  # [kg·m²]
        self.mgl = 2.0  # [N·m]
        self.b = 0.5  # [N·m·s/rad]
        self.fail_at = -1.0  # [s]
        self.crash_at = -1.0  # [s]
        self.crash_flag = ""
        self.segfault_at = -1.0  # [s]
        self.step_wall_s = 0.0  # [s]
        self.mark_file = ""
        self._marked = False
        self.tau = 0.0
        self.q = 0.0
        self.dq = 0.0
        self.ddq = 0.0
        for name in ("I", "mgl", "b", "fail_at", "crash_at", "segfault_at", "step_wall_s"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))
        for name in ("crash_flag", "mark_file"):
            self.register_variable(String(name, causality=Fmi2Causality.parameter,
                                          variability=Fmi2Variability.fixed))
        self.register_variable(Real("tau[1]", causality=Fmi2Causality.input,
                                    getter=lambda: self.tau, setter=self._set_tau))
        for name in ("q", "dq", "ddq"):
            self.register_variable(Real(f"{name}[1]", causality=Fmi2Causality.output,
                                        getter=(lambda n=name: getattr(self, n))))

    def _set_tau(self, value):
        self.tau = value

    def do_step(self, current_time, step_size):
        if self.mark_file and not self._marked:
            self._marked = True
            try:
                with open(self.mark_file, "x") as fh:  # exclusive: the first run only
                    fh.write(str(os.getpid()))
            except FileExistsError:
                pass
        if 0.0 <= self.segfault_at <= current_time:
            os.kill(os.getpid(), signal.SIGSEGV)
        if self.step_wall_s > 0.0:
            time.sleep(self.step_wall_s)
        if 0.0 <= self.fail_at <= current_time:
            raise RuntimeError(f"SweepJoint failed on purpose at t = {current_time}")
        if 0.0 <= self.crash_at <= current_time and self.crash_flag:
            try:
                os.remove(self.crash_flag)  # atomic: one process wins the flag
            except FileNotFoundError:
                pass
            else:
                os._exit(3)
        n_sub = max(1, math.ceil(step_size / 1e-4 - 1e-9))
        dt = step_size / n_sub
        dq_start = self.dq
        for _ in range(n_sub):
            acc = (self.tau - self.b * self.dq - self.mgl * math.sin(self.q)) / self.I
            self.dq += dt * acc
            self.q += dt * self.dq
        self.ddq = (self.dq - dq_start) / step_size
        return True

"""Test FMU: two torque-driven pendulums that fail on purpose at a chosen time.

I_i·q̈_i = τ_i − b·q̇_i − mgl_i·sin(q_i) (I = 1, 1.5 kg·m², mgl = 2, 3 N·m, b = 0.5
N·m·s/rad), semi-implicit Euler on sub-steps of at most 1e-4 s; ``ddq[i]`` is the mean
acceleration over the last communication step [rad/s²].

Fault parameters [s] (negative = never), checked at the start of each ``doStep``
whose ``currentCommunicationPoint`` t satisfies ``t >= value`` (to 1e-9 s):

* ``error_at``: ``do_step`` raises → ``fmi2Error``;
* ``discard_at``: ``do_step`` returns False → ``fmi2Discard``;
* ``nan_at``: the step completes but ``q[1]`` becomes NaN (the controller must refuse it);
* ``hang_at``: ``do_step`` never returns (sleeps in Python until interrupted);
* ``huge_at``: the step completes with ``q[1] = 1e308`` rad and ``dq[1] = -1e308`` rad/s,
  finite values whose control law overflows to a non-finite torque.

``marker`` (String): a file that gets one line per lifecycle call — ``terminate`` (from
``fmi2Terminate``) and ``step <t>`` for the first failing step — so a test can tell which
FMI calls the master made. An exception raised by ``do_step`` trips pythonfmu 0.7's
reference-count bug (it drops the instance, class and log queue references twice); the
same ownerless-reference balance as the plant FMU keeps the host from crashing at exit.
"""

import ctypes
import math
import time

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real, String

N = 2
_incref = ctypes.pythonapi.Py_IncRef
_incref.argtypes = [ctypes.py_object]
_incref.restype = None


class Faulty(Fmi2Slave):
    description = "two pendulums failing on purpose (exocosim reliability test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        _incref(globals())  # pythonfmu's findClass Py_DECREFs the borrowed module dict
        self.I = [1.0, 1.5]  # [kg·m²]
        self.mgl = [2.0, 3.0]  # [N·m]
        self.b = 0.5  # [N·m·s/rad]
        self.dt_sub = 1e-4  # [s]
        self.error_at = -1.0  # [s]
        self.discard_at = -1.0  # [s]
        self.nan_at = -1.0  # [s]
        self.huge_at = -1.0  # [s]
        self.hang_at = -1.0  # [s]
        self.marker = ""
        self.tau = [0.0, 0.0]
        self.q = [0.0, 0.0]
        self.dq = [0.0, 0.0]
        self.ddq = [0.0, 0.0]
        self._noted = False
        for i in range(N):
            self._reg(f"tau[{i + 1}]", "tau", i, Fmi2Causality.input)
            for name in ("q", "dq", "ddq"):
                self._reg(f"{name}[{i + 1}]", name, i, Fmi2Causality.output)
        for name in ("error_at", "discard_at", "nan_at", "huge_at", "hang_at"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))
        self.register_variable(String("marker", causality=Fmi2Causality.parameter,
                                      variability=Fmi2Variability.fixed))

    def _reg(self, fmi_name, attr, i, causality):
        def get():
            return getattr(self, attr)[i]

        def set_(v):
            getattr(self, attr)[i] = v

        self.register_variable(Real(fmi_name, causality=causality, getter=get, setter=set_))

    def _note(self, text):
        if self.marker:
            with open(self.marker, "a", encoding="utf-8") as f:
                f.write(text + "\n")

    @staticmethod
    def _due(at, t):
        return at >= 0.0 and t >= at - 1e-9

    def _balance(self):
        for obj in (self, type(self), self.log_queue):  # pythonfmu drops these twice
            _incref(obj)

    def do_step(self, current_time, step_size):
        t = current_time
        if self._due(self.error_at, t):
            self._note(f"step {t!r} error")
            self._balance()
            raise RuntimeError(f"Faulty: fmi2Error on purpose at t = {t:.6f} s")
        if self._due(self.hang_at, t):
            self._note(f"step {t!r} hang")
            try:
                while True:
                    time.sleep(0.01)
            except BaseException:
                self._note("hang interrupted")
                self._balance()
                raise
        if self._due(self.discard_at, t):
            if not self._noted:
                self._note(f"step {t!r} discard")
                self._noted = True
            return False
        n_sub = max(1, math.ceil(step_size / self.dt_sub - 1e-9))
        dt = step_size / n_sub
        dq_start = list(self.dq)
        for _ in range(n_sub):
            for i in range(N):
                acc = self.tau[i] - self.b * self.dq[i] - self.mgl[i] * math.sin(self.q[i])
                self.dq[i] += dt * acc / self.I[i]
                self.q[i] += dt * self.dq[i]
        self.ddq = [(self.dq[i] - dq_start[i]) / step_size for i in range(N)]
        if self._due(self.nan_at, t):
            self.q[0] = math.nan
        if self._due(self.huge_at, t):
            self.q[0], self.dq[0] = 1e308, -1e308
        return True

    def terminate(self):
        self._note("terminate")

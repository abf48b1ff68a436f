"""Test FMU: ten independent torque-driven pendulums, a foreign plant with the exoskeleton's
joint count and variable names (``q[i]``, ``dq[i]``, ``ddq[i]``, ``tau[i]``, i = 1..10).

I·q̈_i = τ_i − b·q̇_i − mgl·sin(q_i), semi-implicit Euler on sub-steps of at most 1e-4 s;
``ddq[i]`` is the mean acceleration over the last communication step.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Real

N = 10


class TenJoint(Fmi2Slave):
    description = "ten torque-driven pendulums (exocosim test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.I = 1.0  # [kg·m²]
        self.mgl = 2.0  # [N·m]
        self.b = 0.5  # [N·m·s/rad]
        self.tau = [0.0] * N
        self.q = [0.0] * N
        self.dq = [0.0] * N
        self.ddq = [0.0] * N
        for i in range(N):
            self._reg(f"tau[{i + 1}]", "tau", i, Fmi2Causality.input)
            for name in ("q", "dq", "ddq"):
                self._reg(f"{name}[{i + 1}]", name, i, Fmi2Causality.output)

    def _reg(self, fmi_name, attr, i, causality):
        def get():
            return getattr(self, attr)[i]

        def set_(v):
            getattr(self, attr)[i] = v

        self.register_variable(Real(fmi_name, causality=causality, getter=get, setter=set_))

    def do_step(self, current_time, step_size):
        n_sub = max(1, math.ceil(step_size / 1e-4 - 1e-9))
        dt = step_size / n_sub
        dq_start = list(self.dq)
        for _ in range(n_sub):
            for i in range(N):
                acc = (self.tau[i] - self.b * self.dq[i] - self.mgl * math.sin(self.q[i]))
                self.dq[i] += dt * acc / self.I
                self.q[i] += dt * self.dq[i]
        self.ddq = [(self.dq[i] - dq_start[i]) / step_size for i in range(N)]
        return True

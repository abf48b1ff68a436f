"""Test FMU: two independent gravity pendulums driven by joint torques (a foreign plant).

I_i·q̈_i = τ_i − b·q̇_i − mgl_i·sin(q_i), integrated with semi-implicit Euler on exact
sub-steps of at most ``dt_sub``; ``ddq[i]`` is the mean acceleration over the last
communication step, (q̇(t+h) − q̇(t))/h. ``fail_at`` [s] ≥ 0: doStep raises from then on.
"""

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

N = 2


class TwoJoint(Fmi2Slave):
    description = "two torque-driven pendulums (exocosim test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.I = [1.0, 1.5]  # [kg·m²]
        self.mgl = [2.0, 3.0]  # [N·m]
        self.b = 0.5  # [N·m·s/rad]
        self.dt_sub = 1e-4  # [s]
        self.fail_at = -1.0  # [s]
        self.q0 = [0.0, 0.0]
        self.tau = [0.0, 0.0]
        self.q = [0.0, 0.0]
        self.dq = [0.0, 0.0]
        self.ddq = [0.0, 0.0]
        for i in range(N):
            self._reg(f"I[{i + 1}]", "I", i, Fmi2Causality.parameter, Fmi2Variability.fixed)
            self._reg(f"mgl[{i + 1}]", "mgl", i, Fmi2Causality.parameter, Fmi2Variability.fixed)
            self._reg(f"q0[{i + 1}]", "q0", i, Fmi2Causality.parameter, Fmi2Variability.fixed)
            self._reg(f"tau[{i + 1}]", "tau", i, Fmi2Causality.input, None)
            for name in ("q", "dq", "ddq"):
                self._reg(f"{name}[{i + 1}]", name, i, Fmi2Causality.output, None)
        for name in ("b", "fail_at"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.fixed))

    def _reg(self, fmi_name, attr, i, causality, variability):
        def get():
            return getattr(self, attr)[i]

        def set_(v):
            getattr(self, attr)[i] = v

        kw = {} if variability is None else {"variability": variability}
        self.register_variable(Real(fmi_name, causality=causality, getter=get, setter=set_,
                                    **kw))

    def exit_initialization_mode(self):
        self.q = list(self.q0)
        self.dq = [0.0] * N

    def do_step(self, current_time, step_size):
        if 0.0 <= self.fail_at <= current_time:
            raise RuntimeError(f"TwoJoint failed on purpose at t = {current_time}")
        n_sub = max(1, math.ceil(step_size / self.dt_sub - 1e-9))
        dt = step_size / n_sub
        dq_start = list(self.dq)
        for _ in range(n_sub):
            for i in range(N):
                acc = (self.tau[i] - self.b * self.dq[i] - self.mgl[i] * math.sin(self.q[i]))
                self.dq[i] += dt * acc / self.I[i]
                self.q[i] += dt * self.dq[i]
        self.ddq = [(self.dq[i] - dq_start[i]) / step_size for i in range(N)]
        return True

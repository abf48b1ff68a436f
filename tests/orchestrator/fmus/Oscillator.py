"""Test FMU without inputs: s = A·sin(ω·t), c = A·cos(ω·t) evaluated exactly at each step end.

Also an Integer step counter and a Boolean ``positive`` (s > 0), so the master's
Integer/Boolean paths are exercised.
"""

import math

from pythonfmu import Boolean, Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


class Oscillator(Fmi2Slave):
    description = "A·sin(ω t) and A·cos(ω t) without inputs (exocosim test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.amplitude = 1.0  # [-]
        self.omega = 2.0  # [rad/s]
        self.s = 0.0
        self.c = 1.0
        self.count = 0
        self.positive = False
        self.register_variable(Real("amplitude", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable))
        self.register_variable(Real("omega", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable))
        self.register_variable(Real("s", causality=Fmi2Causality.output))
        self.register_variable(Real("c", causality=Fmi2Causality.output))
        self.register_variable(Integer("count", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete))
        self.register_variable(Boolean("positive", causality=Fmi2Causality.output,
                                       variability=Fmi2Variability.discrete))

    def exit_initialization_mode(self):
        self.c = self.amplitude

    def do_step(self, current_time, step_size):
        t = current_time + step_size
        self.s = self.amplitude * math.sin(self.omega * t)
        self.c = self.amplitude * math.cos(self.omega * t)
        self.count += 1
        self.positive = self.s > 0.0
        return True

"""Test FMU: y = k·u, computed in doStep from the input set before the step.

``mode`` is an unused Integer input (so connection type checks have an Integer target).
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real


class Gain(Fmi2Slave):
    description = "y = k u (exocosim test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.k = 1.0
        self.u = 0.0
        self.y = 0.0
        self.mode = 0
        self.register_variable(Real("k", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.tunable))
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("y", causality=Fmi2Causality.output))
        self.register_variable(Integer("mode", causality=Fmi2Causality.input,
                                       variability=Fmi2Variability.discrete))

    def do_step(self, current_time, step_size):
        self.y = self.k * self.u
        return True

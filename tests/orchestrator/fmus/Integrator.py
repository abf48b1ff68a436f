"""Test FMU: x_{k+1} = x_k + h·u_k (explicit Euler over one communication step).

``fail_at`` [s]: doStep raises (fmi2Error) once the step starts at or after it;
``discard_at`` [s]: doStep returns False (fmi2Discard) from then on. Negative = never.
"""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Integrator(Fmi2Slave):
    description = "x' = u by explicit Euler per communication step (exocosim test FMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.u = 0.0
        self.x0 = 0.0
        self.x = 0.0
        self.fail_at = -1.0
        self.discard_at = -1.0
        self.register_variable(Real("u", causality=Fmi2Causality.input))
        self.register_variable(Real("x0", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("fail_at", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("discard_at", causality=Fmi2Causality.parameter,
                                    variability=Fmi2Variability.fixed))
        self.register_variable(Real("x", causality=Fmi2Causality.output))

    def exit_initialization_mode(self):
        self.x = self.x0

    def do_step(self, current_time, step_size):
        if 0.0 <= self.fail_at <= current_time:
            raise RuntimeError(f"integrator failed on purpose at t = {current_time}")
        if 0.0 <= self.discard_at <= current_time:
            return False
        self.x = self.x + step_size * self.u
        return True

"""A heading autopilot as an FMU (built by PythonFMU in tests/fmi/test_osp.py): the PID of shipsym's rudder
command `autopilot`, sampled at the communication steps."""
import math
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Autopilot(Fmi2Slave):
    """A PID heading autopilot: rudder command = -(kp e + ki integral(e) + kd r), e = psi - psi_ref wrapped."""

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.psi = 0.0
        self.r = 0.0
        self.heading = 0.0
        self.kp = 1.0
        self.ki = 0.0
        self.kd = 0.0
        self.integral = 0.0
        self.command = 0.0
        self.register_variable(Real("psi", causality=Fmi2Causality.input))
        self.register_variable(Real("r", causality=Fmi2Causality.input))
        for name in ("heading", "kp", "ki", "kd"):
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        self.register_variable(Real("command", causality=Fmi2Causality.output))

    def error(self):
        e = self.psi - self.heading
        return math.atan2(math.sin(e), math.cos(e))

    def do_step(self, current_time, step_size):
        self.integral += self.error() * step_size
        self.command = -(self.kp * self.error() + self.ki * self.integral + self.kd * self.r)
        return True

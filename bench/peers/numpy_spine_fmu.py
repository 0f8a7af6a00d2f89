"""The numpy method of characteristics (moc_numpy.py) wrapped as an FMI 2.0 co-simulation FMU
with PythonFMU, as a Python engineer would ship it: `pythonfmu build -f numpy_spine_fmu.py
moc_numpy.py`. Same input and head output names as the spine FMU, a `cells` parameter; the
input is held over each step (PythonFMU offers no input derivatives)."""

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

import moc_numpy


class NumpySpine(Fmi2Slave):
    author = "ViscoelasticSpine developers"
    description = "Maxwell spine rod by the method of characteristics in numpy (benchmark peer)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.baseAcceleration = 0.0
        self.headAcceleration = 0.0
        self.cells = 100
        self.rod = None
        self.register_variable(Real("baseAcceleration", causality=Fmi2Causality.input))
        self.register_variable(Real("headAcceleration", causality=Fmi2Causality.output))
        self.register_variable(Integer("cells", causality=Fmi2Causality.parameter,
                                       variability=Fmi2Variability.fixed))

    def exit_initialization_mode(self):
        self.rod = moc_numpy.NumpyRod(self.cells)

    def do_step(self, current_time, step_size):
        self.rod.set_input(self.baseAcceleration)
        self.headAcceleration = self.rod.advance(step_size)
        return True

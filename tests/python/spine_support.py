"""Constants and helpers shared by the fmpy-driven tests (imported by the test modules)."""

import os
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]

#: Standard gravity, m/s2.
G = 9.80665
#: The paper's low-level test: a 4.5 g plateau reached by a linear ramp.
PLATEAU = 4.5 * G
RISE = 0.05
STOP = 0.3

#: The paper's constants, as in the model description.
LENGTH = 0.762
DENSITY = 1855.4
YOUNGS_MODULUS = 1.197e6


def target_dir():
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        return Path(target) if Path(target).is_absolute() else REPO / target
    return REPO / "target"


def fmu_path(version):
    env = {"2.0": "VISCOELASTIC_SPINE_FMU2", "3.0": "VISCOELASTIC_SPINE_FMU3"}[version]
    path = Path(os.environ.get(env) or target_dir() / "fmu" / version / "ViscoelasticSpine.fmu")
    if not path.is_file():
        pytest.fail(f"{path} does not exist: build it with `cargo xtask fmu`")
    return path


def ramp_schedule(plateau=PLATEAU, rise=RISE, stop=STOP):
    """Corners (t, value) of the ramp input, each corner given twice.

    fmpy sends the slope on the left of a table point, and at a table point repeated in time it
    sends the slope on the right (after the event); repeating the corners (t = 0 and the end of
    the rise) makes every slope it sends the slope of the step that follows. The lead-in point
    before t = 0 exists because fmpy sends slope 0 at the first table point.
    """
    return [(-1.0, 0.0), (0.0, 0.0), (0.0, 0.0), (rise, plateau), (rise, plateau), (stop, plateau)]


def input_table(schedule):
    """The schedule as an fmpy input signal for `baseAcceleration`."""
    dtype = [("time", np.float64), ("baseAcceleration", np.float64)]
    return np.array(schedule, dtype=dtype)


def fix_fmpy_input_derivative_buffer(monkeypatch=None):
    """Works around an fmpy 0.3.32 bug that makes `set_input_derivatives=True` fail.

    fmpy's `Input` allocates the buffer for the input derivatives with room for 9 values whatever
    the number of continuous inputs, then assigns the derivatives of the actual inputs to it, which
    ctypes refuses unless there are exactly 9 ("Can only assign sequence of same size"). This
    resizes the buffer to the number of inputs; which values and slopes fmpy sends is unchanged.
    With pytest's `monkeypatch` the fix ends with the test; without it (`cargo xtask demo`) it
    holds for the process.
    """
    import fmpy.simulation as simulation

    original = simulation.Input.__init__

    def init(self, *args, **kwargs):
        original(self, *args, **kwargs)
        if getattr(self, "t", None) is None:
            return
        self.continuous = [
            info._replace(derivatives=(info.derivatives._type_ * len(info.vrs))())
            if len(info.derivatives) != len(info.vrs)
            else info
            for info in self.continuous
        ]

    if monkeypatch is None:
        simulation.Input.__init__ = init
    else:
        monkeypatch.setattr(simulation.Input, "__init__", init)

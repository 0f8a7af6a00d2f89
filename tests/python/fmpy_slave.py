"""A spine FMU instance driven step by step through fmpy's FMU2Slave / FMU3Slave classes.

Also a command-line worker for the cross-process test: given a serialized FMU state, it restores
it in a fresh instance of a fresh process and continues with the same inputs.
"""

import json
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

G = 9.80665
STATIONS = 11


class Unpacked:
    """One extracted FMU, shared by all the instances made from it (fmpy loads its library once)."""

    def __init__(self, path):
        self.path = str(path)
        self.md = read_model_description(self.path)
        self.version = "2.0" if self.md.fmiVersion == "2.0" else "3.0"
        self.dir = extract(self.path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}


class Slave:
    def __init__(self, unpacked, name="spine"):
        self.u = unpacked
        kwargs = dict(
            guid=unpacked.md.guid,
            unzipDirectory=unpacked.dir,
            modelIdentifier=unpacked.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.v2 = unpacked.version == "2.0"
        self.fmu = FMU2Slave(**kwargs) if self.v2 else FMU3Slave(**kwargs)
        self.fmu.instantiate()
        if self.v2:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0)
        self.fmu.exitInitializationMode()
        self.t = 0.0
        vr = unpacked.vr
        self.input_vr = vr["baseAcceleration"]
        self.scalar_vrs = [vr["headAcceleration"], vr["hipStress"], vr["spineCompression"]]
        if self.v2:
            self.stress_vrs = [vr[f"stress[{j}]"] for j in range(1, STATIONS + 1)]
        else:
            self.stress_vrs = [vr["stress"]]

    def set_input(self, value):
        if self.v2:
            self.fmu.setReal([self.input_vr], [value])
        else:
            self.fmu.setFloat64([self.input_vr], [value])

    def get_input(self):
        if self.v2:
            return self.fmu.getReal([self.input_vr])[0]
        return self.fmu.getFloat64([self.input_vr])[0]

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def outputs(self):
        """Head acceleration, hip stress, compression and the 11 station stresses."""
        if self.v2:
            return self.fmu.getReal(self.scalar_vrs + self.stress_vrs)
        return self.fmu.getFloat64(self.scalar_vrs) + self.fmu.getFloat64(
            self.stress_vrs, nValues=STATIONS
        )

    def save(self):
        return (self.fmu.getFMUstate() if self.v2 else self.fmu.getFMUState()), self.t

    def restore(self, saved):
        state, t = saved
        if self.v2:
            self.fmu.setFMUstate(state)
        else:
            self.fmu.setFMUState(state)
        self.t = t

    def serialize(self, saved):
        state, _ = saved
        if self.v2:
            return self.fmu.serializeFMUstate(state)
        return self.fmu.serializeFMUState(state)

    def deserialize(self, data, t):
        state = self.fmu.deSerializeFMUstate(data) if self.v2 else self.fmu.deserializeFMUState(data)
        return state, t

    def free_state(self, saved):
        state, _ = saved
        if self.v2:
            self.fmu.freeFMUstate(state)
        else:
            self.fmu.freeFMUState(state)

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def ramp(t, plateau=4.5 * G, rise=0.05):
    return plateau * min(t / rise, 1.0)


def drive(slave, steps, h, t0, plateau=4.5 * G):
    """`steps` steps of `h` from `t0` with the ramp held over each step; the outputs after each."""
    rows = []
    for k in range(steps):
        slave.set_input(ramp(t0 + k * h, plateau))
        slave.step(h)
        rows.append(slave.outputs())
    return rows


def main():
    """Worker: FMU path, serialized state file, its time, steps, step size -> JSON rows."""
    path, state_file, t, steps, h = sys.argv[1:6]
    unpacked = Unpacked(path)
    slave = Slave(unpacked, "restored-elsewhere")
    with open(state_file, "rb") as f:
        data = f.read()
    saved = slave.deserialize(data, float(t))
    slave.restore(saved)
    rows = drive(slave, int(steps), float(h), float(t))
    slave.free_state(saved)
    slave.close()
    # repr round-trips every double exactly.
    json.dump([[repr(x) for x in row] for row in rows], sys.stdout)


if __name__ == "__main__":
    main()

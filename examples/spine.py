"""Shared helper of the examples: the packaged ViscoelasticSpine FMU driven through fmpy.

The examples run the FMU as a co-simulation host would: fmpy reads the model description,
extracts the FMU once and loads its binary; an instance is created once and, between runs, reset
and given new parameters (``youngsModulus`` is a fixed parameter, so a new value needs a reset and
a new initialization; ``viscosity`` is tunable). fmpy's ``simulate_fmu`` would do the same work,
but re-extracts and re-instantiates on every call, which dominates a run of a few milliseconds;
this loop calls fmpy's FMI functions directly with buffers allocated once.

The input is a piecewise-linear base acceleration given by its corners ``(t, value)`` (a time
given twice is a jump). The communication grid always contains the corners, so that with FMI 2.0
(``fmi2SetRealInputDerivatives``, order 1) every step receives its exact linear input. FMI 3.0 has
no input derivatives: its input is held over a step, and we hold the step's mean value (the value
at its midpoint), splitting the steps over a sloped input to at most the FMU's internal step
(`internalStepSize`); the outputs then come at those extra points too.
"""

from __future__ import annotations

import bisect
import ctypes
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description

REPO = Path(__file__).resolve().parents[1]

#: Standard gravity, m/s2 (the model description's display unit g uses the same factor).
G = 9.80665
#: Number of stress stations x = 0, L/10, ..., L.
STATIONS = 11

#: The paper's constants, as the FMU's start values (2.5 ft, 3.6 slug/ft3, 2.5e4 lbf/ft2).
LENGTH = 0.762
DENSITY = 1855.4
YOUNGS_MODULUS = 1.197e6
VISCOSITY = 1e5

SCALARS = (
    "headAcceleration",
    "hipStress",
    "spineCompression",
    "peakHeadAcceleration",
    "peakHeadAccelerationTime",
    "peakCompressiveStress",
    "peakStressPosition",
    "peakStressTime",
)
CALCULATED = ("waveSpeed", "waveTravelTime", "internalStepSize")


def target_dir() -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        return Path(target) if Path(target).is_absolute() else REPO / target
    return REPO / "target"


def output_dir(name: str) -> Path:
    """Where an example writes its pictures and tables: target/examples/<name>/."""
    path = target_dir() / "examples" / name
    path.mkdir(parents=True, exist_ok=True)
    return path


def fmu_path(version: str = "2.0") -> Path:
    env = {"2.0": "VISCOELASTIC_SPINE_FMU2", "3.0": "VISCOELASTIC_SPINE_FMU3"}[version]
    path = Path(os.environ.get(env) or target_dir() / "fmu" / version / "ViscoelasticSpine.fmu")
    if not path.is_file():
        raise SystemExit(f"{path} does not exist: build it with `cargo xtask fmu`")
    return path


def ramp(plateau: float, rise: float) -> list[tuple[float, float]]:
    """The paper's input: a linear ramp from 0 at t = 0 to `plateau` at t = `rise`, then held."""
    if rise <= 0.0:
        return [(0.0, 0.0), (0.0, plateau)]
    return [(0.0, 0.0), (rise, plateau)]


def overshoot_ramp(plateau: float, rise: float, overshoot: float, settle: float):
    """A ramp that overshoots to (1 + overshoot) * plateau at its end and returns linearly to the
    plateau over `settle` seconds (the input flaw the paper blames for its first-peak error)."""
    return [(0.0, 0.0), (rise, (1.0 + overshoot) * plateau), (rise + settle, plateau)]


class Schedule:
    """Piecewise-linear function of time from its corners; constant before and after them."""

    #: Relative distance within which a time counts as a corner (hosts accumulate time in floating
    #: point).
    SNAP = 1e-9

    def __init__(self, corners):
        self.t = [float(t) for t, _ in corners]
        self.v = [float(v) for _, v in corners]
        if not self.t or any(b < a for a, b in zip(self.t, self.t[1:])):
            raise ValueError("corner times must be given and must not decrease")

    def after(self, t: float) -> tuple[float, float]:
        """Value and slope just after `t`."""
        tol = self.SNAP * max(1.0, abs(t))
        k = bisect.bisect_right(self.t, t + tol)
        if k == 0:
            return self.v[0], 0.0
        if k == len(self.t):
            return self.v[-1], 0.0
        t0, v0, t1, v1 = self.t[k - 1], self.v[k - 1], self.t[k], self.v[k]
        slope = (v1 - v0) / (t1 - t0)
        return v0 + slope * (t - t0), slope

    def __call__(self, t):
        """Values at the times `t` (right-continuous at jumps)."""
        return np.array([self.after(float(x))[0] for x in np.atleast_1d(t)])


def grid(stop: float, dt: float, corners) -> np.ndarray:
    """Communication points 0, dt, 2 dt, ..., stop, with every corner inside (0, stop) added."""
    n = int(round(stop / dt))
    uniform = np.linspace(0.0, n * dt, n + 1)
    if abs(n * dt - stop) > 1e-12 * stop:
        uniform = np.append(uniform[uniform < stop], stop)
    points = sorted(set(float(t) for t, _ in corners if 0.0 < t < stop))
    tol = 1e-9 * max(dt, 1e-300)
    merged = [t for t in uniform if all(abs(t - c) > tol for c in points)] if points else list(uniform)
    return np.array(sorted(merged + points))


@dataclass
class Units:
    """A variable's unit and the display units its unit definition declares (FMI: display =
    factor * value + offset)."""

    unit: str | None
    display_unit: str | None
    display_units: dict

    def to(self, value, display: str):
        factor, offset = self.display_units[display]
        return factor * np.asarray(value) + offset

    def from_(self, value, display: str):
        factor, offset = self.display_units[display]
        return (np.asarray(value) - offset) / factor


class Spine:
    """One extracted FMU (FMI 2.0 or 3.0) and one reusable co-simulation instance."""

    def __init__(self, version: str = "2.0", path: str | os.PathLike | None = None):
        self.version = version
        self.path = Path(path) if path else fmu_path(version)
        self.md = read_model_description(str(self.path))
        if not self.md.fmiVersion.startswith(version[0]):
            raise ValueError(f"{self.path} is FMI {self.md.fmiVersion}, not {version}")
        self.fmi2 = version.startswith("2")
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.vr = {name: v.valueReference for name, v in self.variables.items()}
        enum = self.variables["material"].declaredType
        self.materials = {item.name: int(item.value) for item in enum.items}
        self._unzipped = extract(str(self.path))
        self._slave = None
        if self.fmi2:
            from fmpy.fmi2 import FMU2Slave as Slave
        else:
            from fmpy.fmi3 import FMU3Slave as Slave
        self._Slave = Slave
        self._buffers = {}

    # -- units -------------------------------------------------------------------------------

    def units(self, name: str) -> Units:
        """The unit of variable `name` and its declared display units, from the model
        description."""
        var = self.variables[name]
        unit = var.unit or (var.declaredType.unit if var.declaredType else None)
        display = var.displayUnit or (var.declaredType.displayUnit if var.declaredType else None)
        table = {}
        for u in self.md.unitDefinitions:
            if u.name == unit:
                table = {d.name: (float(d.factor), float(d.offset or 0.0)) for d in u.displayUnits}
        if unit:
            table.setdefault(unit, (1.0, 0.0))
        return Units(unit, display, table)

    # -- instance ----------------------------------------------------------------------------

    def _instantiate(self):
        slave = self._Slave(
            guid=self.md.guid,
            unzipDirectory=self._unzipped,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="spine",
        )
        slave.instantiate()
        self._slave = slave

    def _start(self, params: dict, stop: float):
        """Reset (or create) the instance, set the parameters and initialize it at t = 0."""
        if self._slave is None:
            self._instantiate()
        else:
            self._slave.reset()
        s = self._slave
        for name in params:
            if name not in self.vr:
                raise KeyError(f"the FMU has no variable {name!r}")
        flags = {k: bool(v) for k, v in params.items() if self.variables[k].type == "Boolean"}
        reals = {k: float(v) for k, v in params.items()
                 if k not in ("material", "cells") and k not in flags}
        if flags:
            s.setBoolean([self.vr[k] for k in flags], list(flags.values()))
        material = params.get("material")
        if isinstance(material, str):
            material = self.materials[material]
        if self.fmi2:
            if reals:
                s.setReal([self.vr[k] for k in reals], list(reals.values()))
            ints = {}
            if material is not None:
                ints["material"] = int(material)
            if "cells" in params:
                ints["cells"] = int(params["cells"])
            if ints:
                s.setInteger([self.vr[k] for k in ints], list(ints.values()))
            s.setupExperiment(startTime=0.0, stopTime=stop)
            s.enterInitializationMode()
            s.exitInitializationMode()
        else:
            if reals:
                s.setFloat64([self.vr[k] for k in reals], list(reals.values()))
            if material is not None:
                s.setInt64([self.vr["material"]], [int(material)])
            if "cells" in params:
                s.setInt32([self.vr["cells"]], [int(params["cells"])])
            s.enterInitializationMode(startTime=0.0, stopTime=stop)
            s.exitInitializationMode()
        return s

    def _get(self, names, stress: bool):
        """A reader returning the named scalars (and the 11 stresses) as one numpy row."""
        key = (tuple(names), stress)
        if key in self._buffers:
            return self._buffers[key]
        if self.fmi2:
            vrs = [self.vr[n] for n in names]
            if stress:
                vrs += [self.vr[f"stress[{j}]"] for j in range(1, STATIONS + 1)]
            vr = (ctypes.c_uint * len(vrs))(*vrs)
            buf = (ctypes.c_double * len(vrs))()

            def read():
                self._slave.fmi2GetReal(self._slave.component, vr, len(vrs), buf)
                return np.frombuffer(buf, dtype=np.float64).copy()

        else:
            vrs = [self.vr[n] for n in names] + ([self.vr["stress"]] if stress else [])
            n_values = len(names) + (STATIONS if stress else 0)
            vr = (ctypes.c_uint * len(vrs))(*vrs)
            buf = (ctypes.c_double * n_values)()

            def read():
                self._slave.fmi3GetFloat64(self._slave.component, vr, len(vrs), buf, n_values)
                return np.frombuffer(buf, dtype=np.float64).copy()

        self._buffers[key] = read
        return read

    def calculated(self, **params) -> dict:
        """The calculated parameters (waveSpeed, waveTravelTime, internalStepSize) for `params`."""
        self._start(params, stop=1.0)
        values = self._get(CALCULATED, stress=False)()
        self._slave.terminate()
        return dict(zip(CALCULATED, values))

    def simulate(
        self,
        corners,
        stop: float,
        dt: float | None = None,
        times=None,
        outputs=("headAcceleration",),
        stress: bool = False,
        **params,
    ) -> dict:
        """Runs the FMU from rest with the piecewise-linear base acceleration `corners`.

        The communication points are `times` if given (they must start at 0 and contain the
        corners inside the run for an exact FMI 2.0 input), else 0, dt, ..., stop plus the corners.
        With FMI 3.0, steps over a sloped input are split (see the module's doc).
        Returns numpy arrays keyed by variable name at the communication points, plus `time`,
        `baseAcceleration` and (with `stress`) `stress` of shape (n, 11), x = 0 first.
        """
        schedule = Schedule(corners)
        if times is None:
            if dt is None:
                raise ValueError("give dt or times")
            t = grid(stop, dt, corners)
        else:
            t = np.asarray(times, dtype=np.float64)
            if t[0] != 0.0:
                raise ValueError("the first communication point must be 0")
        s = self._start(params, stop=float(t[-1]))
        if not self.fmi2:
            t = self._refine_held(t, schedule)
        names = list(outputs)
        read = self._get(names, stress)
        rows = np.empty((len(t), len(names) + (STATIONS if stress else 0)))
        base = np.empty(len(t))
        vr_in = (ctypes.c_uint * 1)(self.vr["baseAcceleration"])
        value = (ctypes.c_double * 1)()
        order = (ctypes.c_int * 1)(1)
        slope = (ctypes.c_double * 1)()
        comp = s.component
        fmi2 = self.fmi2
        for i in range(len(t)):
            if i > 0:
                if fmi2:
                    s.fmi2DoStep(comp, t[i - 1], t[i] - t[i - 1], 1)
                else:
                    s.doStep(t[i - 1], t[i] - t[i - 1])
            rows[i] = read()
            v, d = schedule.after(t[i])
            base[i] = v
            if i + 1 < len(t):
                if fmi2:
                    value[0] = v
                    slope[0] = d
                    s.fmi2SetReal(comp, vr_in, 1, value)
                    s.fmi2SetRealInputDerivatives(comp, vr_in, 1, order, slope)
                else:
                    value[0] = v + 0.5 * d * (t[i + 1] - t[i])
                    s.fmi3SetFloat64(comp, vr_in, 1, value, 1)
        s.terminate()
        result = {"time": t, "baseAcceleration": base}
        for k, name in enumerate(names):
            result[name] = rows[:, k]
        if stress:
            result["stress"] = rows[:, len(names) :]
        return result

    def _refine_held(self, t, schedule):
        """FMI 3.0 holds the input over a step: split the steps over a sloped input to at most
        the FMU's internal step, so that holding errs by at most half an internal step's rise."""
        h = float(self._get(("internalStepSize",), stress=False)()[0])
        points = [float(t[0])]
        for a, b in zip(t[:-1], t[1:]):
            if schedule.after(float(a))[1] != 0.0 and b - a > h:
                n = int(np.ceil((b - a) / h))
                points.extend(float(a + (b - a) * k / n) for k in range(1, n))
            points.append(float(b))
        return np.array(points)

    def close(self):
        if self._slave is not None:
            try:
                self._slave.freeInstance()
            finally:
                self._slave = None
        if self._unzipped:
            shutil.rmtree(self._unzipped, ignore_errors=True)
            self._unzipped = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def dlf(result, plateau: float) -> float:
    """Dynamic load factor: the FMU's peak head acceleration over the input plateau."""
    return float(result["peakHeadAcceleration"][-1]) / plateau


def fig_setup():
    """matplotlib without a display; PNGs whose text is readable at the width the docs show."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams.update({"figure.dpi": 100, "savefig.dpi": 100, "font.size": 10,
                         "legend.fontsize": 9})
    return plt


# -- batch runs (the sweep's Dask tasks call these on the workers) ------------------------------

#: Peak outputs a sweep records, read at the end of each run.
PEAKS = (
    "peakHeadAcceleration",
    "peakHeadAccelerationTime",
    "peakCompressiveStress",
    "peakStressPosition",
    "peakStressTime",
)

_WORKER_SPINES: dict = {}


def ramp_peaks(spine: Spine, youngs_modulus, viscosity, rise, plateau, stop=0.3, dt=1e-3,
               cells=100, material="Maxwell") -> dict:
    """One full FMU run of a ramp; its peak outputs at the end."""
    r = spine.simulate(ramp(plateau, rise), stop, dt=dt, outputs=PEAKS, youngsModulus=youngs_modulus,
                       viscosity=viscosity, cells=cells, material=material)
    return {name: float(r[name][-1]) for name in PEAKS}


def worker_spine(fmu_bytes: bytes, version: str) -> Spine:
    """A Spine per worker process, from the FMU's bytes (so that workers need no shared files)."""
    import atexit
    import hashlib
    import tempfile

    key = (hashlib.sha256(fmu_bytes).hexdigest(), version)
    if key not in _WORKER_SPINES:
        folder = Path(tempfile.mkdtemp(prefix="spine-fmu-"))
        path = folder / "ViscoelasticSpine.fmu"
        path.write_bytes(fmu_bytes)
        spine = Spine(version, path)
        _WORKER_SPINES[key] = spine

        def cleanup():
            spine.close()
            shutil.rmtree(folder, ignore_errors=True)

        atexit.register(cleanup)
    return _WORKER_SPINES[key]


def run_batch(fmu_bytes: bytes, version: str, points, stop=0.3, dt=1e-3, cells=100):
    """Runs each point (youngsModulus, viscosity, rise, plateau); returns their peak rows and the
    CPU seconds the worker process spent on them."""
    import time

    spine = worker_spine(fmu_bytes, version)
    begin = time.process_time()
    rows = [
        tuple(ramp_peaks(spine, e, eta, rise, plateau, stop, dt, cells).values())
        for e, eta, rise, plateau in points
    ]
    return rows, time.process_time() - begin

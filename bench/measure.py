"""The Python side of the benchmarks: the peers' answers (checked against the FMU before they
are timed) and their costs. Every cost is CPU time of this process (time.process_time), the
median over repetitions; variants compared in a ratio run interleaved in every repetition."""

import statistics
import time
from pathlib import Path

import numpy as np

from peers.moc_numpy import NumpyRod, ramp_heads
from peers.mol_scipy import MolRod

G = 9.80665
PLATEAU = 4.5 * G
RISE = 0.05
H = 1e-3


def ramp(t):
    """Value and slope of the 4.5 g ramp just after t."""
    return (PLATEAU * t / RISE, PLATEAU / RISE) if t < RISE else (PLATEAU, 0.0)


def cpu():
    return time.process_time()


def median(xs):
    return statistics.median(xs)


def load_reference(path):
    """(times, exact head accelerations) from examples/exact_reference's CSV."""
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], data[:, 1]


def errors(values, exact):
    e = np.abs(np.asarray(values) - exact) / PLATEAU
    return float(e.max()), float(np.sqrt(np.mean(e * e)))


# -- FMUs through fmpy ----------------------------------------------------------------------------

class FmpySlave:
    """A co-simulation FMU (2.0 or 3.0) driven by fmpy's low-level classes, as a Python user's
    own step loop would: set the input, step, read the head."""

    def __init__(self, unzipdir, cells=None):
        from fmpy import read_model_description
        md = read_model_description(unzipdir)
        self.version = md.fmiVersion
        vrs = {v.name: v.valueReference for v in md.modelVariables}
        self.vr_in = [vrs["baseAcceleration"]]
        self.vr_head = [vrs["headAcceleration"]]
        ident = md.coSimulation.modelIdentifier
        if self.version == "2.0":
            from fmpy.fmi2 import FMU2Slave
            self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=ident,
                                 instanceName="bench")
            self.instantiated_at = cpu()
            self.fmu.instantiate()
            self.fmu.setupExperiment(startTime=0.0)
            if cells is not None and "cells" in vrs:
                self.fmu.setInteger([vrs["cells"]], [int(cells)])
            self.fmu.enterInitializationMode()
            self.fmu.exitInitializationMode()
            self.set = self.fmu.setReal
            self.get = self.fmu.getReal
        else:
            from fmpy.fmi3 import FMU3Slave
            self.fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=ident,
                                 instanceName="bench")
            self.instantiated_at = cpu()
            self.fmu.instantiate()
            if cells is not None and "cells" in vrs:
                self.fmu.setInt32([vrs["cells"]], [int(cells)])
            self.fmu.enterInitializationMode(startTime=0.0)
            self.fmu.exitInitializationMode()
            self.set = self.fmu.setFloat64
            self.get = self.fmu.getFloat64
        self.time = 0.0

    def set_input(self, value):
        self.set(self.vr_in, [value])

    def set_input_derivative(self, slope):
        self.fmu.setRealInputDerivatives(self.vr_in, [1], [slope])

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def head(self):
        return self.get(self.vr_head)[0]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def extract(fmu_path, into):
    from fmpy import extract as fmpy_extract
    into = Path(into)
    into.mkdir(parents=True, exist_ok=True)
    # The version folder keeps the 2.0 and 3.0 FMUs of one model apart.
    name = f"{Path(fmu_path).stem}-{Path(fmu_path).parent.name}"
    return fmpy_extract(str(fmu_path), unzipdir=str(into / name))


def held_loop(slave, steps, t0=0.0, h=H):
    """`steps` host steps of `h` (1 ms) with the ramp held at each communication point; heads."""
    heads = np.empty(steps)
    t = t0
    for k in range(steps):
        slave.set_input(ramp(t)[0])
        slave.step(h)
        t += h
        heads[k] = slave.head()
    return heads


def numpy_held(cells, steps, h=H):
    """The numpy peer in the same host loop as held_loop."""
    rod = NumpyRod(cells)
    heads = np.empty(steps)
    t = 0.0
    for k in range(steps):
        rod.set_input(ramp(t)[0])
        heads[k] = rod.advance(h)
        t += h
    return heads


def grid_step(cells):
    """The internal step of the rod with `cells` cells (paper constants)."""
    return NumpyRod(cells).dt


# The spine FMU corrects its head acceleration between grid times for input corners that reach
# the head inside a grid interval (src/rod); the peers, written as a Python engineer would, just
# interpolate. So their answers are compared on the grid: communication steps of 3 internal
# steps (0.9 ms at N = 100), every communication point a grid time, where both give the grid
# values of the same scheme. The timed loops then use 1 ms steps.
GRID_STEPS_PER_CHECK_STEP = 3


def fmu_exact_ramp(unzipdir, cells, times, cost=None):
    """Heads of an FMI 2.0 FMU at `times`, fed the exact ramp (input derivatives, the corner on a
    communication point). With a list `cost`, appends the CPU seconds from instantiation to the
    end of the run."""
    s = FmpySlave(unzipdir, cells)
    points = sorted(set(float(t) for t in times) | {RISE})
    wanted = {float(t) for t in times}
    out = {}
    t = 0.0
    v, d = ramp(0.0)
    s.set_input(v)
    s.set_input_derivative(d)
    for p in points:
        s.step(p - t)
        t = p
        v, d = ramp(t)
        s.set_input(v)
        s.set_input_derivative(d)
        if p in wanted:
            out[p] = s.head()
    if cost is not None:
        cost.append(cpu() - s.instantiated_at)
    s.close()
    return np.array([out[float(x)] for x in times])


# -- same answer first ----------------------------------------------------------------------------

# The held ramp's difference between the FMU and the peers, of the plateau: the first held
# value's front (see check_same_answers), about 7e-6 at N = 100 and 4e-5 at N = 40.
HELD_JUMP_LIMIT = 1e-4


def check_same_answers(spine2_dir, numpy_fmu_dir, times, exact, cells=100, steps=300,
                       mol_cells=200):
    """Each peer's answer against the spine FMU's before anything is timed. Returns a dict of
    the differences (fractions of the plateau); raises AssertionError when one disagrees."""
    res = {}
    h = GRID_STEPS_PER_CHECK_STEP * grid_step(cells)
    s = FmpySlave(spine2_dir, cells)
    ours = held_loop(s, steps, h=h)
    s.close()
    # The numpy method of characteristics is the same scheme: the same answer to round-off for
    # an input without jumps (the exact ramp below). The held ramp's first value is a jump from
    # rest, whose front the FMU carries analytically (src/rod/front.rs) and the peers do not:
    # held, they differ by that front's correction, below HELD_JUMP_LIMIT.
    res["numpy_vs_fmu_held"] = float(
        np.max(np.abs(numpy_held(cells, steps, h=h) - ours)) / PLATEAU)
    if numpy_fmu_dir is not None:
        p = FmpySlave(numpy_fmu_dir, cells)
        theirs = held_loop(p, steps, h=h)
        p.close()
        res["pythonfmu_vs_fmu_held"] = float(np.max(np.abs(theirs - ours)) / PLATEAU)
    ours_exact = fmu_exact_ramp(spine2_dir, cells, times)
    res["numpy_vs_fmu_exact_ramp"] = float(
        np.max(np.abs(ramp_heads(cells, PLATEAU, RISE, times) - ours_exact)) / PLATEAU)
    res["fmu_error_exact_ramp"] = errors(ours_exact, exact)[0]
    # The method of lines is another discretisation: the same answer within its own error,
    # which is measured against the exact solution in the sweep.
    mol, _ = MolRod(mol_cells).solve_ramp(PLATEAU, RISE, times, method="BDF", rtol=1e-8)
    res["mol_bdf_vs_fmu_max"] = float(np.max(np.abs(mol - ours_exact)) / PLATEAU)
    res["mol_bdf_vs_fmu_rms"] = float(np.sqrt(np.mean((mol - ours_exact) ** 2)) / PLATEAU)
    res["mol_bdf_error_max"] = errors(mol, exact)[0]
    for key, limit in (("numpy_vs_fmu_held", HELD_JUMP_LIMIT),
                       ("pythonfmu_vs_fmu_held", HELD_JUMP_LIMIT),
                       ("numpy_vs_fmu_exact_ramp", 1e-9)):
        if key in res:
            assert res[key] <= limit, f"{key}: {res[key]:.3e} of the plateau > {limit}"
    assert res["mol_bdf_vs_fmu_max"] <= 3e-2, res
    assert res["mol_bdf_vs_fmu_rms"] <= 3e-3, res
    return res


# -- costs ---------------------------------------------------------------------------------------

def numpy_step_cost(cells=100, steps=2000, reps=7):
    """Median CPU seconds per internal step of the numpy peer."""
    rod = NumpyRod(cells)
    rod.set_input(PLATEAU)
    samples = []
    for _ in range(reps):
        t0 = cpu()
        for _ in range(steps):
            rod.grid_step()
        samples.append((cpu() - t0) / steps)
    return median(samples)


def numpy_vs_fmu_step(spine_dir, cells=100, steps=400, reps=31):
    """The numpy peer's CPU per internal step over the spine FMU's, as the median of paired
    samples in this process: each repetition times `steps` internal steps of numpy, then one
    `doStep` of the FMU spanning 25 times as many (so the FMI call is a small part of it). The
    FMU's figure includes its FMI layer and the per-call work, so the ratio is a lower bound
    for the core's. Returns (ratio, numpy seconds per step, FMU seconds per step), medians."""
    rod = NumpyRod(cells)
    rod.set_input(PLATEAU)
    s = FmpySlave(spine_dir, cells)
    s.set_input(PLATEAU)
    fmu_steps = 25 * steps
    h = fmu_steps * rod.dt
    s.step(h)
    ratios, theirs, ours = [], [], []
    for _ in range(reps):
        t0 = cpu()
        for _ in range(steps):
            rod.grid_step()
        a = (cpu() - t0) / steps
        t0 = cpu()
        s.step(h)
        b = (cpu() - t0) / fmu_steps
        ratios.append(a / b)
        theirs.append(a)
        ours.append(b)
    s.close()
    return median(ratios), median(theirs), median(ours)


def fmpy_overhead(dirs, steps=300, reps=101, numpy_steps=30, pairs=()):
    """CPU seconds per 1 ms step through fmpy's low-level loop at N = 100 for each named unzipped
    FMU in `dirs`: the median over `reps` samples of `steps` steps, the FMUs taking turns within
    every repetition. A name containing 'PythonFMU' runs `numpy_steps` per sample (it is two
    orders slower). Returns (medians, ratios): for each `(a, b)` in `pairs`, the median over
    the repetitions of a's sample over b's from the same repetition. Short samples taken in
    turns see the same state of a shared machine, so the paired ratio is far less noisy than a
    ratio of medians."""
    slaves = {name: FmpySlave(d, 100) for name, d in dirs.items()}
    for s in slaves.values():
        held_loop(s, 20)
    samples = {name: [] for name in slaves}
    for _ in range(reps):
        for name, s in slaves.items():
            n = numpy_steps if "PythonFMU" in name else steps
            t0 = cpu()
            held_loop(s, n, t0=s.time)
            samples[name].append((cpu() - t0) / n)
    for s in slaves.values():
        s.close()
    ratios = {f"{a} / {b}": median([x / y for x, y in zip(samples[a], samples[b])])
              for a, b in pairs if a in samples and b in samples}
    return {name: median(v) for name, v in samples.items()}, ratios


def fmpy_simulate_overhead(dirs, short=0.5, long=2.0, reps=5, pairs=()):
    """fmpy.simulate_fmu (the usual call: input table of the ramp, one output recorded) on
    unzipped FMUs, at N = 100 for the spine, each FMU taking its turn in every repetition with a
    run of `short` and one of `long` simulated seconds in 1 ms steps. The cost per step is the
    difference of the two runs over the steps between them, so that what simulate_fmu does once
    per call (read and validate the model description, load the library, instantiate) cancels;
    that per-call cost is reported apart. Returns a dict of medians over the repetitions:
    `step` (CPU s per step), `call` (CPU s per call besides the steps), `whole` (CPU s per step
    of the `long` run, calls included), and for each `(a, b)` in `pairs` the medians of the
    ratios of a's figure over b's from the same repetition: `step_ratio`, `whole_ratio`."""
    from fmpy import simulate_fmu

    def run(d, stop_time):
        signal = np.array([(0.0, 0.0), (RISE, PLATEAU), (stop_time, PLATEAU)],
                          dtype=[("time", float), ("baseAcceleration", float)])
        t0 = cpu()
        simulate_fmu(d, stop_time=stop_time, output_interval=H, step_size=H, input=signal,
                     output=["headAcceleration"])
        return cpu() - t0

    n_short, n_long = round(short / H), round(long / H)
    samples = {name: [] for name in dirs}
    for _ in range(reps):
        for name, d in dirs.items():
            a, b = run(d, short), run(d, long)
            step = (b - a) / (n_long - n_short)
            samples[name].append(dict(step=step, call=a - n_short * step, whole=b / n_long))
    out = {key: {name: median([x[key] for x in v]) for name, v in samples.items()}
           for key in ("step", "call", "whole")}
    for key in ("step", "whole"):
        out[f"{key}_ratio"] = {
            f"{a} / {b}": median([x[key] / y[key] for x, y in zip(samples[a], samples[b])])
            for a, b in pairs if a in samples and b in samples}
    return out


def accuracy_numpy(times, exact, ns, reps=3, cap=120.0):
    """Error and CPU of the numpy peer on the exact ramp for each N (stops at the cap)."""
    rows = []
    spent = 0.0
    for n in ns:
        costs = []
        heads = None
        for _ in range(reps):
            t0 = cpu()
            heads = ramp_heads(n, PLATEAU, RISE, times)
            costs.append(cpu() - t0)
        spent += sum(costs)
        mx, rms = errors(heads, exact)
        rows.append(dict(cells=n, max_error=mx, rms_error=rms, cpu_seconds=median(costs)))
        if spent > cap:
            break
    return rows


def accuracy_fmpy(unzipdir, times, exact, ns, reps=3):
    """Error and CPU of the spine FMU (FMI 2.0) driven by fmpy from Python, exact ramp."""
    rows = []
    for n in ns:
        costs = []
        heads = None
        for _ in range(reps):
            heads = fmu_exact_ramp(unzipdir, n, times, cost=costs)
        mx, rms = errors(heads, exact)
        rows.append(dict(cells=n, max_error=mx, rms_error=rms, cpu_seconds=median(costs)))
    return rows


def accuracy_mol(times, exact, ns, method, rtol=1e-10, cap=120.0, targets=(1e-4, 1e-6)):
    """Error and CPU of the method of lines for each N until the smallest target is reached or
    the CPU cap for this method is spent. Returns (rows, capped) where capped says whether the
    cap stopped the sweep (or a run) before the smallest target was reached."""
    rows = []
    start = cpu()
    # On a machine shared with other work CPU time runs slower than the clock: the wall-time
    # cap (twice the CPU cap) bounds how long the sweep takes.
    wall_end = time.monotonic() + 2.0 * cap
    capped = False
    for n in ns:
        remaining = cap - (cpu() - start)
        if remaining <= 0 or time.monotonic() >= wall_end:
            capped = True
            break
        try:
            heads, c = MolRod(n).solve_ramp(PLATEAU, RISE, times, method=method, rtol=rtol,
                                            deadline=cpu() + remaining,
                                            wall_deadline=wall_end)
        except TimeoutError:
            rows.append(dict(cells=n, max_error=None, rms_error=None,
                             cpu_seconds=remaining, timed_out=True))
            capped = True
            break
        mx, rms = errors(heads, exact)
        rows.append(dict(cells=n, max_error=mx, rms_error=rms, cpu_seconds=c, rtol=rtol))
        if mx <= min(targets):
            break
    else:
        capped = not any(r["max_error"] is not None and r["max_error"] <= min(targets)
                         for r in rows)
    return rows, capped

"""The benchmarks at small sizes: every peer gives the FMU's answer before anything is timed,
the no-op FMU behaves as declared, and the whole benchmark command (bench/run.py --quick) runs
and writes its report. Speed itself is never asserted here (benchmarks print figures)."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from spine_support import REPO, fmu_path

sys.path.insert(0, str(REPO / "bench"))

import fmus  # noqa: E402
import measure  # noqa: E402
from peers.moc_numpy import NumpyRod, ramp_heads  # noqa: E402
from peers.mol_scipy import MolRod  # noqa: E402

PLATEAU = measure.PLATEAU


@pytest.fixture(scope="module")
def unzipped(tmp_path_factory):
    """The spine FMUs, the no-op FMUs and the PythonFMU peer, unzipped for fmpy."""
    into = tmp_path_factory.mktemp("fmus")
    noop = fmus.noop()
    dirs = {
        "spine2": measure.extract(fmu_path("2.0"), into),
        "spine3": measure.extract(fmu_path("3.0"), into),
        "noop2": measure.extract(noop["2.0"], into),
        "noop3": measure.extract(noop["3.0"], into),
        "numpy2": measure.extract(fmus.pythonfmu_spine(), into),
    }
    return dirs


@pytest.fixture(scope="module")
def reference():
    """Exact head accelerations at t = j tau/25 up to 0.1 s (examples/exact_reference)."""
    cargo = os.environ.get("CARGO", "cargo")
    out = subprocess.run([cargo, "run", "--quiet", "--example", "exact_reference", "--",
                          "--end", "0.1"], cwd=REPO, check=True, capture_output=True, text=True,
                         stdin=subprocess.DEVNULL).stdout
    data = np.array([[float(x) for x in line.split(",")] for line in out.splitlines()[1:]])
    return data[:, 0], data[:, 1]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_noop_fmu_holds_the_input_over_a_step(unzipped, version):
    s = measure.FmpySlave(unzipped["noop2" if version == "2.0" else "noop3"])
    s.set_input(3.5)
    assert s.head() == 0.0, "no direct feed-through"
    s.step(1e-3)
    assert s.head() == 3.5
    s.set_input(-1.25)
    s.step(2e-3)
    assert s.head() == -1.25
    s.close()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_numpy_method_of_characteristics_gives_the_fmus_answer(unzipped, version):
    # On the grid (communication points at grid times), where the FMU's between-grid kink
    # correction does not apply: the same scheme gives the same values.
    cells, steps = 40, 120
    h = measure.GRID_STEPS_PER_CHECK_STEP * measure.grid_step(cells)
    s = measure.FmpySlave(unzipped["spine2" if version == "2.0" else "spine3"], cells)
    ours = measure.held_loop(s, steps, h=h)
    s.close()
    theirs = measure.numpy_held(cells, steps, h=h)
    assert np.max(np.abs(ours)) > 0.5 * PLATEAU, "the response reached the head"
    # The held ramp's first value is a jump from rest, whose front the FMU carries and the peer
    # does not (see measure.HELD_JUMP_LIMIT); without jumps they agree to round-off (the exact
    # ramp's test below).
    assert np.max(np.abs(theirs - ours)) <= measure.HELD_JUMP_LIMIT * PLATEAU


def test_pythonfmu_peer_gives_the_fmus_answer(unzipped):
    cells, steps = 40, 80
    h = measure.GRID_STEPS_PER_CHECK_STEP * measure.grid_step(cells)
    s = measure.FmpySlave(unzipped["spine2"], cells)
    ours = measure.held_loop(s, steps, h=h)
    s.close()
    p = measure.FmpySlave(unzipped["numpy2"], cells)
    theirs = measure.held_loop(p, steps, h=h)
    p.close()
    assert np.max(np.abs(ours)) > 0.5 * PLATEAU
    assert np.max(np.abs(theirs - ours)) <= measure.HELD_JUMP_LIMIT * PLATEAU


def test_exact_ramp_peers_and_fmu_agree_and_converge(unzipped, reference):
    times, exact = reference
    assert times.size > 50 and np.max(exact) > PLATEAU
    errs = []
    for cells in (25, 50):
        ours = measure.fmu_exact_ramp(unzipped["spine2"], cells, times)
        theirs = ramp_heads(cells, PLATEAU, measure.RISE, times)
        assert np.max(np.abs(theirs - ours)) <= 1e-9 * PLATEAU
        errs.append(measure.errors(ours, exact)[0])
    # Second order against the exact solution (4 x from N = 25 to 50, within a margin).
    assert errs[1] < errs[0] / 3.5, errs
    assert errs[1] < 1e-4


def test_method_of_lines_agrees_within_its_own_error(unzipped, reference):
    times, exact = reference
    ours = measure.fmu_exact_ramp(unzipped["spine2"], 100, times)
    rms = []
    for cells in (25, 100):
        for method in ("BDF", "LSODA"):
            mol, cpu = MolRod(cells).solve_ramp(PLATEAU, measure.RISE, times, method=method,
                                                rtol=1e-9)
            assert cpu > 0.0
            d = np.abs(mol - ours) / PLATEAU
            assert d.max() <= 5e-2, (cells, method, d.max())
            if method == "BDF":
                rms.append(measure.errors(mol, exact)[1])
    assert rms[1] < rms[0], f"the method of lines converges: rms {rms}"


def test_mol_sweep_stops_at_the_cap(reference):
    times, exact = reference
    rows, capped = measure.accuracy_mol(times, exact, [25, 50, 100000], "BDF", cap=2.0)
    assert capped, "N = 100000 cannot finish in 2 s"
    assert rows[0]["cells"] == 25 and rows[0]["max_error"] > 1e-4
    assert rows[-1].get("timed_out")


def test_numpy_rod_refuses_too_few_cells():
    with pytest.raises(ValueError):
        NumpyRod(1)


def test_the_benchmark_command_runs_and_writes_its_report(tmp_path):
    env = dict(os.environ,
               VISCOELASTIC_SPINE_FMU2=str(fmu_path("2.0")),
               VISCOELASTIC_SPINE_FMU3=str(fmu_path("3.0")))
    subprocess.run([sys.executable, str(REPO / "bench" / "run.py"), "--quick", "--cap", "2",
                    "--skip-sweep", "--out", str(tmp_path)], cwd=REPO, env=env, check=True,
                   stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL)
    results = json.loads((tmp_path / "results.json").read_text())
    report = (tmp_path / "report.md").read_text()
    for section in ("## Targets", "## Core throughput", "## FMI overhead", "## Peers",
                    "## Accuracy per cost", "## Real time"):
        assert section in report
    for png in ("bench_error_vs_cpu.png", "bench_throughput.png"):
        assert (tmp_path / png).stat().st_size > 10_000
    host = results["host"]
    assert {"core", "spine FMI 2.0", "no-op FMI 2.0", "PythonFMU numpy FMI 2.0"} <= set(
        host["overhead_ns_per_step"])
    assert all(v > 0 for v in host["overhead_ns_per_step"].values())
    assert [r["cells"] for r in host["real_time"]] == [100, 1000, 10000]
    # The compiled host's accuracy sweep converges at second order against the exact solution.
    acc = {r["cells"]: r["max_error"] for r in host["accuracy"]}
    assert acc[50] < acc[25] / 3.5 and acc[100] < acc[50] / 3.5
    # Held, the FMU carries the first held value's jump as a front and the peers do not; with
    # the exact ramp (no jump) they are the same scheme to round-off.
    assert results["checks"]["numpy_vs_fmu_held"] <= measure.HELD_JUMP_LIMIT
    assert results["checks"]["pythonfmu_vs_fmu_held"] <= measure.HELD_JUMP_LIMIT
    assert results["checks"]["numpy_vs_fmu_exact_ramp"] <= 1e-9
    assert {r["cells"] for r in results["rod"]} == {10, 100, 1000, 10000}
    # Every law's paired ratio to the Maxwell rod, which is 1 against itself in every round.
    ratios = results["rod_ratios"]
    assert {(r["cells"], r["material"]) for r in ratios} == {
        (r["cells"], r["material"]) for r in results["rod"]}
    for r in ratios:
        if r["material"] == "Maxwell":
            assert r["portable"] == 1.0 and r["avx2"] in (None, 1.0)
        else:
            assert r["portable"] > 0 and (r["avx2"] is None or r["avx2"] > 0)

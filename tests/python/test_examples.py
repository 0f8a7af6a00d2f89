"""The examples (examples/paper.py, fit.py, sweep.py) run on a small size, and their figures.

Each example runs as a user runs it, as a script in a subprocess, through the packaged FMUs (it
fails, not skips, when they are missing). The checks are on what the scripts write
(target/examples/<name>/*.json, *.csv, *.png) and, for the sweep, against single runs.
"""

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from spine_support import (
    REPO,
    fix_fmpy_input_derivative_buffer,
    fmu_path,
    input_table,
    ramp_schedule,
    target_dir,
)

EXAMPLES = REPO / "examples"
sys.path.insert(0, str(EXAMPLES))

import spine  # noqa: E402  (examples/spine.py, the examples' own helper)


def run_example(name, *args):
    env = dict(os.environ)
    # The examples find the FMUs where the tests do.
    env["VISCOELASTIC_SPINE_FMU2"] = str(fmu_path("2.0"))
    env["VISCOELASTIC_SPINE_FMU3"] = str(fmu_path("3.0"))
    env["MPLBACKEND"] = "Agg"
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / f"{name}.py"), *args],
        cwd=REPO,
        env=env,
        capture_output=True,
        text=True,
        stdin=subprocess.DEVNULL,
        timeout=600,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout, target_dir() / "examples" / name


def png_ok(path: Path):
    assert path.is_file(), path
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", path
    assert path.stat().st_size > 5000, path


def three_digits(x):
    return f"{x:.3g}"


@pytest.fixture(scope="module")
def paper():
    stdout, out = run_example("paper", "--quick")
    return stdout, json.loads((out / "summary.json").read_text()), out


@pytest.fixture(scope="module")
def fit():
    stdout, out = run_example("fit", "--quick", "--bootstrap", "8")
    return stdout, json.loads((out / "fit.json").read_text()), out


@pytest.fixture(scope="module")
def sweep():
    stdout, out = run_example("sweep", "--quick", "--workers", "2", "--no-progress")
    with open(out / "results.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    return stdout, json.loads((out / "sweep.json").read_text()), rows


# -- paper.py --------------------------------------------------------------------------------


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_paper_wave_speeds_in_the_papers_units(paper, version):
    _, summary, _ = paper
    fast, slow = summary["wave_speeds"][version]
    # E = 3.6e4 lbf/ft2, 3.6 slug/ft3, 2.5 ft: 100 ft/s and 0.025 s.
    assert fast["E_lbf_ft2"] == 3.6e4
    assert three_digits(fast["waveSpeed_ft_s"]) == "100"
    assert three_digits(fast["waveTravelTime_s"]) == "0.025"
    assert three_digits(fast["waveTravelTime_ms"]) == "25"
    # The paper's average E = 2.5e4 lbf/ft2: about 83 ft/s and 0.03 s.
    assert slow["E_lbf_ft2"] == 2.5e4
    assert three_digits(slow["waveSpeed_ft_s"]) == "83.3"
    assert three_digits(slow["waveTravelTime_s"]) == "0.03"
    for row in (fast, slow):
        # The calculated parameters are the FMU's, consistent in SI with sqrt(E/rho) and L/c.
        assert row["waveSpeed_m_s"] == pytest.approx(
            math.sqrt(row["youngsModulus_Pa"] / (3.6 / 0.0019403203319797162)), rel=1e-12
        )
        assert row["waveTravelTime_s"] == pytest.approx(0.762 / row["waveSpeed_m_s"], rel=1e-12)


def test_paper_dynamic_load_factor_answer(paper):
    stdout, summary, _ = paper
    dlf = summary["dlf"]
    # Elastic rod: exactly 2 for rise times up to 2 L/c (the d'Alembert sum), less for longer ones.
    assert dlf["elastic_max"] == pytest.approx(2.0, abs=1e-9)
    assert dlf["elastic_short_rise_min"] == pytest.approx(2.0, abs=1e-9)
    assert dlf["elastic_long_rise_max"] < 1.99
    # Maxwell rod: strictly below 2 over the whole grid, down to a step and to heavy damping ...
    assert 0.0 < dlf["maxwell_grid_min"] and dlf["maxwell_grid_max"] < 2.0
    assert 0.0 in dlf["rise_over_T"] and min(dlf["kT"]) <= 1e-4 and max(dlf["kT"]) >= 30
    # ... and not because of the grid: four times the cells give the same load factors.
    for r in dlf["refined"]:
        coarse, fine = r["dlf"]
        assert fine == pytest.approx(coarse, abs=1e-4) and fine < 2.0
    # ... while a 10 % overshoot of the input at the end of the ramp does exceed 2.
    assert dlf["overshoot_input_dlf"] > 2.0
    assert "exceed a dynamic load factor of 2 under a ramp? No." in stdout
    # The ramp responses: the elastic rod's peak is twice the plateau, the Maxwell rod's less.
    for level in ("4.5g", "10g"):
        assert summary["ramps"][f"{level}_Elastic"]["dlf"] == pytest.approx(2.0, abs=1e-9)
        assert 1.0 < summary["ramps"][f"{level}_Maxwell"]["dlf"] < 2.0


def test_paper_stress_maps_mark_the_fmus_peak(paper):
    _, summary, out = paper
    for level, plateau in (("4.5g", 4.5 * spine.G), ("10g", 10 * spine.G)):
        s = summary["stress"][level]
        # The FMU tracks its peak on the internal grid: at least as compressive as any sample.
        assert s["peakCompressiveStress_Pa"] <= s["map_min_Pa"] < 0
        assert 0.0 <= s["peakStressPosition_m"] <= spine.LENGTH
        assert 0.0 < s["peakStressTime_s"] <= 0.3
    # Linear model: the peak scales with the plateau.
    a, b = summary["stress"]["4.5g"], summary["stress"]["10g"]
    assert b["peakCompressiveStress_Pa"] / a["peakCompressiveStress_Pa"] == pytest.approx(10 / 4.5)
    for name in ("ramps", "complete", "dlf", "stress_xt", "creep"):
        png_ok(out / f"{name}.png")


def test_paper_creep_maxwell_rod_has_no_static_stiffness(paper):
    _, summary, _ = paper
    creep = summary["creep"]
    # The elastic rod oscillates about its static compression (between 0 and twice it) ...
    assert 0.0 <= creep["Elastic"] <= 2.0 * creep["elastic_static_m"] * (1 + 1e-9)
    # ... the Maxwell rod keeps shortening at about rho A L^2/(2 eta).
    assert creep["Maxwell"] > 0.7 * creep["maxwell_creep_rate_m_s"] * creep["stop_s"]


# -- fit.py ----------------------------------------------------------------------------------


def test_fit_recovers_clean_constants_within_one_percent(fit):
    _, summary, out = fit
    clean = summary["clean"]
    assert abs(clean["rel_err_youngsModulus"]) < 0.01
    assert abs(clean["rel_err_viscosity"]) < 0.01
    # The start was the paper's (3.6e4 lbf/ft2, 1e6 P), well away from the truth.
    assert summary["start"]["youngsModulus"] / summary["truth"]["youngsModulus"] > 1.2
    png_ok(out / "overlay.png")
    png_ok(out / "family.png")


def test_fit_noisy_uncertainty_covers_truth(fit):
    _, summary, _ = fit
    noisy = summary["noisy"]
    assert noisy["residual_sigma"] == pytest.approx(noisy["noise_sigma"], rel=0.15)
    for name in ("youngsModulus", "viscosity"):
        assert 0.0 < noisy[f"rel_sd_{name}"] < 0.05
        assert abs(noisy[f"z_{name}"]) < 2.0
        # The bootstrap's spread agrees with the asymptotic estimate (8 refits: loosely).
        ratio = noisy["bootstrap"][f"rel_sd_{name}"] / noisy[f"rel_sd_{name}"]
        assert 0.3 < ratio < 3.0
    assert noisy["covers_truth_2sigma"]


def test_fit_overshoot_bias_is_reported_and_absent_with_the_measured_input(fit):
    stdout, summary, _ = fit
    over = summary["overshoot"]
    truth = summary["truth"]
    for name in ("youngsModulus", "viscosity"):
        assert over["measured_input"][name] == pytest.approx(truth[name], rel=0.01)
    assert abs(over["bias_youngsModulus"]) > 1e-3 or abs(over["bias_viscosity"]) > 1e-3
    assert "fitted with the ideal ramp (as the paper): E biased" in stdout
    assert len(summary["family"]) >= 4


def test_fit_reads_a_users_csv(fit):
    _, _, out = fit
    stdout, _ = run_example("fit", "--csv", str(out / "synthetic.csv"))
    result = json.loads((out / "csv_fit.json").read_text())
    assert result["youngsModulus"] == pytest.approx(1.35e6, rel=0.01)
    assert result["viscosity"] == pytest.approx(1.5e5, rel=0.01)
    png_ok(out / "csv_overlay.png")


# -- sweep.py --------------------------------------------------------------------------------


def test_sweep_results_equal_single_runs(sweep):
    _, summary, rows = sweep
    assert summary["points"] == len(rows) == 64
    picks = [rows[k] for k in (0, 13, 38, 63)]
    with spine.Spine("2.0", fmu_path("2.0")) as fmu:
        for row in picks:
            single = spine.ramp_peaks(
                fmu,
                float(row["youngsModulus"]),
                float(row["viscosity"]),
                float(row["rise"]),
                float(row["plateau"]),
            )
            for name, value in single.items():
                assert float(row[name]) == value, (row, name)


def test_sweep_point_equals_fmpy_simulate_fmu(sweep, monkeypatch):
    """fmpy's own simulate_fmu, sending the input derivatives as the sweep's helper does."""
    fix_fmpy_input_derivative_buffer(monkeypatch)
    _, _, rows = sweep
    row = next(r for r in rows if float(r["rise"]) > 0 and float(r["viscosity"]) == 1e5)
    plateau, rise = float(row["plateau"]), float(row["rise"])
    result = simulate_fmu(
        str(fmu_path("2.0")),
        start_values={
            "youngsModulus": float(row["youngsModulus"]),
            "viscosity": float(row["viscosity"]),
        },
        input=input_table(ramp_schedule(plateau, rise, 0.3)),
        set_input_derivatives=True,
        output=list(spine.PEAKS),
        stop_time=0.3,
        output_interval=1e-3,
    )
    for name in spine.PEAKS:
        scale = plateau if "Acceleration" in name and "Time" not in name else abs(float(row[name]))
        assert result[name][-1] == pytest.approx(float(row[name]), abs=1e-9 * scale), name


def test_sweep_reports_throughput_and_speedup(sweep):
    stdout, summary, _ = sweep
    assert summary["workers"] == 2
    assert summary["runs_per_second"]["1"] > 0 and summary["runs_per_second"]["2"] > 0
    assert summary["speedup_1_to_2"] > 0
    assert "speed-up from 1 to 2 workers" in stdout
    # The bound holds over the sweep too.
    assert summary["dlf_max"] < 2.0
    png_ok(target_dir() / "examples" / "sweep" / "sweep_dlf.png")
    png_ok(target_dir() / "examples" / "sweep" / "sweep_stress.png")


# -- the helper -------------------------------------------------------------------------------


def test_helper_fmi3_held_input_follows_fmi2_exact_input():
    """FMI 3.0 holds its input; the helper holds each step's mean over steps no longer than the
    internal step, which keeps the head close to the FMI 2.0 run with the exact linear input."""
    plateau = 4.5 * spine.G
    corners = spine.ramp(plateau, 0.05)
    with spine.Spine("2.0", fmu_path("2.0")) as a, spine.Spine("3.0", fmu_path("3.0")) as b:
        exact = a.simulate(corners, 0.3, dt=1e-3)
        held = b.simulate(corners, 0.3, dt=1e-3)
        h = b.calculated()["internalStepSize"]
    # The ramp's steps were split, and every requested point is still a communication point.
    assert len(held["time"]) > len(exact["time"])
    assert np.all(np.isin(exact["time"], held["time"]))
    on_exact = np.isin(held["time"], exact["time"])
    deviation = np.abs(held["headAcceleration"][on_exact] - exact["headAcceleration"])
    # Holding the mean errs by at most half a step's rise, (plateau / rise) h / 2, in the input;
    # the free end doubles what arrives.
    assert deviation.max() <= plateau / 0.05 * h
    assert deviation.max() > 0.0
    assert np.abs(exact["headAcceleration"]).max() > 1.5 * plateau


# -- rate.py ----------------------------------------------------------------------------------


def test_rate_fits_the_linear_rod_to_the_cross_law_rod():
    """examples/rate.py --quick: every case fitted (a small area error, the fit no worse than
    the rate-zero constants), the trends reported as computed, the figures written."""
    stdout, out = run_example("rate", "--quick")
    summary = json.loads((out / "rate.json").read_text())
    rows = summary["rows"]
    assert len(rows) == 6
    for r in rows:
        assert 0.0 < r["area_error"] < 0.1, r
        # The rate-dependent dashpot is softer than its rate-zero viscosity: so is the fit.
        assert r["viscosity"] < summary["viscosity0"], r
        assert len(r["peaks_nonlinear"]) == 2, r
    # The printed verdicts are those of the numbers in the summary.
    for level, falls in summary["viscosity_falls_with_onset"].items():
        v = [r["viscosity"] for r in rows if r["level_g"] == float(level) and r["series"] == "onset"]
        assert falls == all(b < a for a, b in zip(v, v[1:]))
        assert ("falls with the onset rate" in stdout) or not falls
    for name in ("rate_fits.png", "rate_peaks.png"):
        png_ok(out / name)

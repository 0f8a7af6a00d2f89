"""The packaged FMUs as fmpy sees them: validation, and the paper's ramp against the core."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from spine_support import (
    DENSITY,
    LENGTH,
    PLATEAU,
    RISE,
    STOP,
    YOUNGS_MODULUS,
    fix_fmpy_input_derivative_buffer,
    fmu_path,
    input_table,
    ramp_schedule,
    target_dir,
)

SCALARS = [
    "headAcceleration",
    "hipStress",
    "spineCompression",
    "peakHeadAcceleration",
    "peakHeadAccelerationTime",
    "peakCompressiveStress",
    "peakStressPosition",
    "peakStressTime",
]

#: Material enumeration values in the model description.
ELASTIC, MAXWELL = 1, 2


def test_fmpy_validate_reports_no_problem(fmu):
    assert validate_fmu(fmu) == []
    # The command a user types, too.
    cli = Path(sys.executable).parent / "fmpy"
    done = subprocess.run(
        [str(cli), "validate", fmu], capture_output=True, text=True, stdin=subprocess.DEVNULL
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "No problems found." in done.stdout


def test_every_packaged_fmu_validates():
    """`cargo xtask fmu` packages every FMU of the workspace (the spine, the no-op FMU, ...)."""
    fmus = sorted((target_dir() / "fmu").glob("*/*.fmu"))
    names = {(p.parent.name, p.name) for p in fmus}
    assert {("2.0", "ViscoelasticSpine.fmu"), ("3.0", "ViscoelasticSpine.fmu")} <= names
    for path in fmus:
        assert validate_fmu(str(path)) == [], path


def test_model_description_declares_what_the_ramp_tests_rely_on(version, fmu):
    md = read_model_description(fmu)
    assert md.fmiVersion.startswith(version[0])
    assert md.coSimulation is not None
    assert md.coSimulation.modelIdentifier == "ViscoelasticSpine"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    if version == "2.0":
        assert md.coSimulation.canInterpolateInputs
    for attribute in ("version", "author", "copyright", "license"):
        assert getattr(md, attribute), attribute
    names = {v.name: v for v in md.modelVariables}
    assert names["baseAcceleration"].causality == "input"
    for name in SCALARS:
        assert names[name].causality == "output", name
    if version == "2.0":
        stress = [f"stress[{j}]" for j in range(1, 12)]
        assert all(names[s].causality == "output" for s in stress)
    else:
        assert names["stress"].causality == "output"


def stress_columns(result, version):
    """The 11 station stresses as an (n, 11) array, from either version's result."""
    if version == "2.0":
        return np.column_stack([result[f"stress[{j}]"] for j in range(1, 12)])
    return np.asarray(result["stress"]).reshape(len(result), 11)


CASES = [
    # (version, input derivatives, parameters for fmpy, the same for core_run)
    ("2.0", True, {}, {}),
    ("2.0", False, {}, {}),
    ("3.0", False, {}, {}),
    ("2.0", True, {"material": ELASTIC, "cells": 40}, {"material": "elastic", "cells": 40}),
    ("3.0", False, {"material": ELASTIC, "cells": 40}, {"material": "elastic", "cells": 40}),
    ("2.0", True, {"viscosity": 2.5e5, "cells": 64}, {"viscosity": 2.5e5, "cells": 64}),
    ("3.0", False, {"viscosity": 2.5e5, "cells": 64}, {"viscosity": 2.5e5, "cells": 64}),
]


@pytest.mark.parametrize(
    "version,derivatives,fmu_params,core_params",
    CASES,
    ids=[
        f"fmi{v}-{'derivatives' if d else 'held'}-{'-'.join(f'{k}={x}' for k, x in p.items()) or 'defaults'}"
        for v, d, p, _ in CASES
    ],
)
def test_ramp_through_fmpy_equals_the_core(
    version, derivatives, fmu_params, core_params, core_run, monkeypatch
):
    """fmpy runs the 4.5 g ramp; the core fed the same input at the same communication points
    gives the same outputs to 1e-12 of the plateau (accelerations), of rho A L (stresses) and of
    rho A L^2 / E (compression)."""
    fix_fmpy_input_derivative_buffer(monkeypatch)
    schedule = ramp_schedule()
    result = simulate_fmu(
        str(fmu_path(version)),
        start_time=0.0,
        stop_time=STOP,
        output_interval=1e-3,
        input=input_table(schedule),
        set_input_derivatives=derivatives,
        start_values=fmu_params,
        output=SCALARS + (["stress"] if version == "3.0" else [f"stress[{j}]" for j in range(1, 12)]),
    )
    times = result["time"]
    assert times[0] == 0.0 and np.isclose(times[-1], STOP)
    # The corner of the ramp is a communication point, so the input the FMU sees is exact there.
    assert np.any(np.isclose(times, RISE, rtol=1e-9, atol=0.0))

    core = core_run(times, schedule, linear=derivatives, **core_params)
    stress_scale = DENSITY * PLATEAU * LENGTH
    scales = {
        "headAcceleration": PLATEAU,
        "peakHeadAcceleration": PLATEAU,
        "hipStress": stress_scale,
        "peakCompressiveStress": stress_scale,
        "spineCompression": DENSITY * PLATEAU * LENGTH**2 / YOUNGS_MODULUS,
        "peakStressPosition": LENGTH,
        "peakHeadAccelerationTime": STOP,
        "peakStressTime": STOP,
    }
    compared = SCALARS
    if core_params.get("material") == "elastic":
        # The undamped rod returns to the same extremes every 4 L / c, so which of the equal
        # extremes comes first is decided by the last bit: compare the peak values only.
        argmax = ("peakHeadAccelerationTime", "peakStressTime", "peakStressPosition")
        compared = [n for n in SCALARS if n not in argmax]
    for name in compared:
        error = np.max(np.abs(result[name] - core[name]))
        assert error <= 1e-12 * scales[name], f"{name}: max deviation {error:.3e}"
    fmu_stress = stress_columns(result, version)
    core_stress = np.column_stack([core[f"stress[{j}]"] for j in range(1, 12)])
    assert np.max(np.abs(fmu_stress - core_stress)) <= 1e-12 * stress_scale
    assert np.array_equal(fmu_stress[:, 0], result["hipStress"])

    # Not a vacuous agreement: the head overshoots the plateau, the hip is compressed, the free
    # head end carries no stress.
    assert result["peakHeadAcceleration"][-1] > 1.2 * PLATEAU
    assert result["peakCompressiveStress"][-1] < -0.5 * stress_scale
    assert np.all(fmu_stress[:, 10] == 0.0)

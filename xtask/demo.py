"""The paper's 4.5 g ramp through both ViscoelasticSpine FMUs with fmpy (run by `cargo xtask demo`).

Prints a table of the peaks, and writes target/demo/ramp_4.5g.csv and target/demo/ramp_4.5g.png.
FMI 2.0 gets the ramp exactly (input derivatives, with the corners on communication points);
FMI 3.0 has no input derivatives, so its input is held over each communication step: it gets the
ramp's value at the middle of each step (the step's mean on a linear piece), which keeps the
error second order in the step.
"""

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

# The project's one workaround for fmpy 0.3.32's input-derivative buffer (README, fmpy).
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "python"))
from spine_support import fix_fmpy_input_derivative_buffer  # noqa: E402

G = 9.80665
PLATEAU = 4.5 * G
RISE = 0.05
STOP = 0.3
STEP = 1e-3

OUTPUTS = [
    "headAcceleration",
    "hipStress",
    "spineCompression",
    "peakHeadAcceleration",
    "peakHeadAccelerationTime",
    "peakCompressiveStress",
    "peakStressPosition",
    "peakStressTime",
    "peakStrain",
    "validityExceeded",
    "peakLumbarLoad",
]


def input_table(version):
    if version == "2.0":
        # Every corner twice: at a repeated table time fmpy sends the slope after the corner, and
        # it sends slope 0 at the first table point, hence the lead-in before t = 0.
        points = [(-1.0, 0.0), (0.0, 0.0), (0.0, 0.0), (RISE, PLATEAU), (RISE, PLATEAU), (STOP, PLATEAU)]
    else:
        # fmpy samples the table at each communication point and the FMU holds that value: the
        # table shifted by half a step makes it the value at the step's middle.
        half = STEP / 2
        points = [(-1.0, 0.0), (-half, 0.0), (RISE - half, PLATEAU), (STOP, PLATEAU)]
    return np.array(points, dtype=[("time", np.float64), ("baseAcceleration", np.float64)])


def run(fmu, version):
    stations = ["stress"] if version == "3.0" else [f"stress[{j}]" for j in range(1, 12)]
    result = simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=STOP,
        output_interval=STEP,
        input=input_table(version),
        set_input_derivatives=(version == "2.0"),
        output=OUTPUTS + stations,
    )
    if version == "3.0":
        stress = np.asarray(result["stress"]).reshape(len(result), 11)
    else:
        stress = np.column_stack([result[f"stress[{j}]"] for j in range(1, 12)])
    data = {name: np.asarray(result[name]) for name in ["time"] + OUTPUTS}
    data["stress"] = stress
    return data


def ramp(t):
    return PLATEAU * np.clip(t / RISE, 0.0, 1.0)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fmu2", type=Path, required=True)
    parser.add_argument("--fmu3", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    fix_fmpy_input_derivative_buffer()

    runs = {"FMI 2.0": run(args.fmu2, "2.0"), "FMI 3.0": run(args.fmu3, "3.0")}

    print(f"4.5 g ramp: plateau {PLATEAU:.4f} m/s2 reached in {RISE * 1e3:.0f} ms, {STOP * 1e3:.0f} ms "
          f"simulated, communication step {STEP * 1e3:g} ms")
    print()
    header = (f"{'FMU':8} {'peak head acc.':>15} {'ratio':>6} {'at':>9} "
              f"{'peak compr. stress':>19} {'at x':>8} {'at t':>9} {'peak strain':>12} "
              f"{'valid':>6} {'lumbar load':>12}")
    print(header)
    print("-" * len(header))
    for label, d in runs.items():
        peak = d["peakHeadAcceleration"][-1]
        print(f"{label:8} {peak:10.3f} m/s2 {peak / PLATEAU:6.3f} {d['peakHeadAccelerationTime'][-1] * 1e3:6.2f} ms "
              f"{d['peakCompressiveStress'][-1] / 1e3:15.3f} kPa {d['peakStressPosition'][-1]:6.3f} m "
              f"{d['peakStressTime'][-1] * 1e3:6.2f} ms {d['peakStrain'][-1]:12.4f} "
              f"{'no' if d['validityExceeded'][-1] else 'yes':>6} {d['peakLumbarLoad'][-1]:10.0f} N")
    print()
    if any(d["validityExceeded"][-1] for d in runs.values()):
        print("validityExceeded: the total strain passed strainLimit (0.1): the Maxwell rod creeps "
              "under the held plateau; see README, 'The model, its assumptions and its validity'")
    print()
    a2, a3 = runs["FMI 2.0"], runs["FMI 3.0"]
    if len(a2["time"]) == len(a3["time"]):
        gap = np.max(np.abs(a2["headAcceleration"] - a3["headAcceleration"])) / PLATEAU
        print(f"FMI 3.0 holds its input over each step (here the value at the step's middle): its head "
              f"acceleration differs from FMI 2.0's by at most {gap:.2e} of the plateau")

    csv_path = args.out / "ramp_4.5g.csv"
    with open(csv_path, "w", newline="") as f:
        writer = csv.writer(f)
        columns = ["headAcceleration", "hipStress", "spineCompression"]
        mid = "stress_x=L/2"
        writer.writerow(
            ["time", "baseAcceleration"]
            + [f"{tag}_{c}" for tag in ("fmi2", "fmi3") for c in columns + [mid]]
        )
        for i, t in enumerate(a2["time"]):
            row = [repr(float(t)), repr(float(ramp(t)))]
            for d in (a2, a3):
                if i < len(d["time"]):
                    row += [repr(float(d[c][i])) for c in columns] + [repr(float(d["stress"][i, 5]))]
                else:
                    row += [""] * (len(columns) + 1)
            writer.writerow(row)

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    t_ms = a2["time"] * 1e3
    top.plot(t_ms, ramp(a2["time"]) / G, "k--", lw=1, label="base (hip) input")
    for (label, d), style in zip(runs.items(), ["-", ":"]):
        top.plot(d["time"] * 1e3, d["headAcceleration"] / G, style, label=f"head, {label}")
    top.set_ylabel("acceleration [g]")
    top.set_title("Maxwell rod spine (1968 model), 4.5 g ramp with 50 ms rise")
    top.grid(alpha=0.3)
    top.legend()
    for (label, d), style in zip(runs.items(), ["-", ":"]):
        bottom.plot(d["time"] * 1e3, d["stress"][:, 0] / 1e3, style, label=f"hip (x = 0), {label}")
        bottom.plot(d["time"] * 1e3, d["stress"][:, 5] / 1e3, style, label=f"mid-spine (x = L/2), {label}")
    bottom.set_xlabel("time [ms]")
    bottom.set_ylabel("stress [kPa] (negative: compression)")
    bottom.grid(alpha=0.3)
    bottom.legend(fontsize="small")
    fig.tight_layout()
    png_path = args.out / "ramp_4.5g.png"
    fig.savefig(png_path, dpi=120)
    print(f"wrote {csv_path}")
    print(f"wrote {png_path}")


if __name__ == "__main__":
    main()

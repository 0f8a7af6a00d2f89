"""The ejection example, end to end: one command.

    .venv/bin/python examples/ejection/run.py [--stop 0.5] [--step 1e-4] [--docs]

1. takes the EjectionSeat, ViscoelasticSpine and SeatInjuryCriteria FMUs (FMI 2.0 and 3.0) from
   --fmu-dir, or has `cargo xtask fmu` package them into target/fmu/;
2. runs the coupled system (Seat.hipAcceleration -> Spine.baseAcceleration, Spine.hipForce ->
   Seat.hipForce, Seat.seatAcceleration -> Injury.seatAccelerationZ: the DRI and the Brinkley
   beta of the seat specifications are the seat's) with the same communication step
   - by the Jacobi master on fmpy (examples/ejection/master.py), FMI 2.0 and FMI 3.0,
   - from the SSP package by fmpy.ssp (Ejection.ssp) and by OSP libcosim (Ejection/);
3. compares every recorded signal of every host with the fmpy master's FMI 2.0 run, relative to
   the signal's peak, and fails (exit 1) if any differs by more than 1e-6;
4. sweeps the catapult thrust (the seat pulse) through the master, with the rocket off so that
   the DRI and the peak stress are the catapult's (in the default ejection the rocket changes
   neither), and the communication step (the coupling's first-order convergence);
   the spine's own dynamicResponseIndex is reported beside the seat's DRI: it is the DRI of the
   spine's base input, the pelvis behind the cushion, not of the seat;
5. writes CSV results, summary.json and the pictures under target/examples/ejection/ (and, with
   --docs, the pictures into docs/img/ejection_*.png).
"""

import argparse
import csv
import json
import shutil
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import ejection_fmus as fmus  # noqa: E402
import master  # noqa: E402
import plots  # noqa: E402
import ssp  # noqa: E402

G = 9.80665
TOLERANCE = 1e-6
#: The spine's length (its default), for the stress picture.
SPINE_LENGTH = 0.762
#: The strain up to which the spine FMU's small-strain model is valid (its strainLimit default).
STRAIN_LIMIT = 0.1
#: The lumbar load limit of 14 CFR 25.562(c)(7): 1500 lbf measured between the pelvis and the
#: lumbar column of the test dummy (civil transport seats), N (the spine's lumbarLoadLimit
#: default). The spine's lumbarLoad is the total load between the rod and the pelvis, the 1 g
#: weight included, the nearest output to it.
LUMBAR_LIMIT = 1500 * 4.4482216152605
REFERENCE = "fmpy master (FMI 2.0)"


def write_csv(result, path):
    names = list(result)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(result[n] for n in names)):
            w.writerow([repr(float(v)) for v in row])


def compare(runs, reference=REFERENCE):
    """{host: {signal: max |host - reference| / peak |reference|}}."""
    ref = runs[reference]
    out = {}
    for host, r in runs.items():
        if host == reference:
            continue
        if len(r["time"]) != len(ref["time"]) or np.max(np.abs(r["time"] - ref["time"])) > 1e-9:
            raise RuntimeError(f"{host} has other time points than {reference}")
        out[host] = {}
        for sig in ref:
            if sig == "time":
                continue
            peak = np.max(np.abs(ref[sig]))
            diff = np.max(np.abs(r[sig] - ref[sig]))
            out[host][sig] = float(diff / peak) if peak > 0 else float(diff)
    return out


def figures(r):
    """The headline numbers of one run."""
    catapult = r["Seat.phase"] == 1
    return {
        "exit_velocity": float(r["Seat.exitVelocity"][-1]),
        # The catapult's pulse: the largest seat acceleration within the stroke.
        "peak_seat_g": float(r["Seat.seatAcceleration"][catapult].max() / G),
        "peak_seat_g_any_phase": float(r["Seat.seatAcceleration"].max() / G),
        "peak_hip_g": float(r["Seat.hipAcceleration"].max() / G),
        "peak_head_g": float(r["Spine.headAcceleration"].max() / G),
        "peak_hip_force": float(r["Spine.hipForce"].max()),
        "peak_lumbar_load": float(r["Spine.peakLumbarLoad"][-1]),
        "lumbar_load_ratio": float(r["Spine.peakLumbarLoad"][-1] / LUMBAR_LIMIT),
        # The DRI of the seat specifications: the seat's acceleration (SeatInjuryCriteria).
        "dri": float(r["Injury.maxDRz"][-1]),
        "peak_beta": float(r["Injury.peakBeta"][-1]),
        "peak_beta_time": float(r["Injury.peakBetaTime"][-1]),
        # The spine FMU's own DRI: that of its base input, the pelvis behind the cushion.
        "dri_pelvis": float(r["Spine.dynamicResponseIndex"][-1]),
        "peak_compressive_stress": float(r["Spine.peakCompressiveStress"][-1]),
        # The total compressive strain (elastic and viscous), every node and grid time.
        "peak_strain": float(r["Spine.peakStrain"][-1]),
        "small_strain_valid": bool(r["Spine.peakStrain"][-1] <= STRAIN_LIMIT),
    }


def run_hosts(seat, spine, injury, archive, directory, stop, step, out):
    """The default ejection on every host; the results (also as CSV) and the wall seconds."""
    runs, seconds = {}, {}
    hosts = [
        (REFERENCE, lambda: master.simulate(seat["2.0"], spine["2.0"], injury["2.0"], stop,
                                            step)),
        ("fmpy master (FMI 3.0)",
         lambda: master.simulate(seat["3.0"], spine["3.0"], injury["3.0"], stop, step)),
        ("fmpy.ssp", lambda: ssp.run_fmpy_ssp(archive, stop, step)),
        ("libcosim", lambda: ssp.run_libcosim(directory, stop, step)),
    ]
    for host, run in hosts:
        t0 = time.perf_counter()
        runs[host] = run()
        seconds[host] = time.perf_counter() - t0
        print(f"{host}: {len(runs[host]['time'])} points in {seconds[host]:.2f} s")
        slug = host.replace(" ", "_").replace("(", "").replace(")", "").replace(".", "")
        write_csv(runs[host], out / f"results_{slug}.csv")
    return runs, seconds


def print_agreement(diffs, worst):
    key = ["Seat.hipAcceleration", "Spine.headAcceleration", "Seat.seatAcceleration",
           "Spine.hipForce", "Injury.maxDRz", "Injury.peakBeta"]
    print(f"\nlargest difference from {REFERENCE}, relative to each signal's peak:")
    print(f"{'host':24s}" + "".join(f"{k.split('.')[1][:18]:>20s}" for k in key) + f"{'any signal':>14s}")
    for h, d in diffs.items():
        print(f"{h:24s}" + "".join(f"{d[k]:20.1e}" for k in key) + f"{worst[h]:14.1e}")


def print_default(d):
    print("\ndefault ejection: " + ", ".join(f"{k} {v:.4g}" for k, v in d.items()))
    print(f"DRI (seat) {d['dri']:.2f}, Brinkley beta {d['peak_beta']:.3f} at "
          f"{d['peak_beta_time'] * 1e3:.1f} ms; the spine's dynamicResponseIndex (pelvis) "
          f"{d['dri_pelvis']:.2f}; peak strain {d['peak_strain']:.3f} "
          f"({'within' if d['small_strain_valid'] else 'outside'} the small-strain range); peak "
          f"lumbar load {d['peak_lumbar_load'] / 1e3:.2f} kN = {d['lumbar_load_ratio']:.2f} of the "
          f"1500 lbf lumbar limit")


def thrust_sweep(seat, spine, injury, stop, step):
    """The default ejection over the catapult thrust, without the rocket."""
    sweep = []
    for thrust in [16e3, 18e3, 20e3, 22e3, 24e3, 26.3e3, 28e3, 30e3, 32e3]:
        r = master.simulate(seat["2.0"], spine["2.0"], injury["2.0"], stop, step,
                            parameters={"Seat.catapultThrust": thrust,
                                        "Seat.rocketBurnTime": 0.0})
        sweep.append({"catapult_thrust": thrust, **figures(r)})
        s = sweep[-1]
        print(f"catapult thrust {thrust / 1e3:5.1f} kN: pulse {s['peak_seat_g']:5.2f} g, "
              f"exit {s['exit_velocity']:5.2f} m/s, DRI {s['dri']:5.2f} (pelvis "
              f"{s['dri_pelvis']:5.2f}), beta {s['peak_beta']:5.3f}, "
              f"peak stress {s['peak_compressive_stress'] / 1e3:7.1f} kPa")
    return sweep


def step_convergence(seat, spine, injury, stop, step, reference):
    """The co-simulation's own error: the Jacobi coupling holds each input over a step, so the
    results converge to first order in the communication step."""
    convergence = []
    for h in [1e-3, 5e-4, 2e-4, 1e-4, 5e-5]:
        r = reference if h == step else master.simulate(
            seat["2.0"], spine["2.0"], injury["2.0"], stop, h)
        f = figures(r)
        convergence.append({"communication_step": h, "dri": f["dri"],
                            "dri_pelvis": f["dri_pelvis"], "peak_beta": f["peak_beta"],
                            "exit_velocity": f["exit_velocity"],
                            "peak_head_g": f["peak_head_g"]})
        print(f"communication step {h:7.1e} s: DRI {f['dri']:.4f} (pelvis "
              f"{f['dri_pelvis']:.4f}), beta {f['peak_beta']:.4f}, exit "
              f"{f['exit_velocity']:.4f} m/s, peak head {f['peak_head_g']:.3f} g")
    return convergence


def draw(runs, sweep, out, docs):
    """The pictures under `out` (with `docs`, also into docs/img/); their names."""
    ref = runs[REFERENCE]
    pictures = {
        "ejection_accelerations.png": lambda p: plots.accelerations(ref, p),
        "ejection_stress.png": lambda p: plots.stress(ref, SPINE_LENGTH, p),
        "ejection_criteria.png": lambda p: plots.criteria(
            ref, figures(ref), {"z+": 15.2, "lumbar": LUMBAR_LIMIT}, p),
        "ejection_agreement.png": lambda p: plots.agreement(
            runs, REFERENCE, ["Seat.hipAcceleration", "Spine.headAcceleration"], p),
    }
    if sweep:
        pictures["ejection_dri_sweep.png"] = lambda p: plots.dri_sweep(sweep, figures(ref), p)
    for name, picture in pictures.items():
        picture(out / name)
        if docs:
            img = HERE.parents[1] / "docs" / "img"
            img.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(out / name, img / name)
    return list(pictures)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--stop", type=float, default=0.5, help="stop time [s]")
    ap.add_argument("--step", type=float, default=1e-4, help="communication step [s]")
    ap.add_argument("--fmu-dir", type=Path, default=None,
                    help="take <dir>/<2.0|3.0>/<id>.fmu instead of running `cargo xtask fmu`")
    ap.add_argument("--docs", action="store_true", help="also write docs/img/ejection_*.png")
    ap.add_argument("--no-sweep", action="store_true", help="skip the thrust and step sweeps")
    args = ap.parse_args(argv)

    out = fmus.output_dir()
    out.mkdir(parents=True, exist_ok=True)
    paths = fmus.packaged(args.fmu_dir)
    seat, spine = paths["EjectionSeat"], paths["ViscoelasticSpine"]
    injury = paths["SeatInjuryCriteria"]
    fmi2 = {"Seat": seat["2.0"], "Spine": spine["2.0"], "Injury": injury["2.0"]}
    archive, directory = ssp.build(fmi2, out / "ssp", args.stop, args.step)
    print(f"SSP: {archive} and {directory}")

    runs, seconds = run_hosts(seat, spine, injury, archive, directory, args.stop, args.step, out)
    diffs = compare(runs)
    worst = {h: max(d.values()) for h, d in diffs.items()}
    print_agreement(diffs, worst)

    ref = runs[REFERENCE]
    summary = {"stop_time": args.stop, "communication_step": args.step,
               "default": figures(ref), "agreement": diffs, "worst_agreement": worst,
               "wall_seconds": seconds}
    print_default(summary["default"])

    sweep = []
    if not args.no_sweep:
        sweep = thrust_sweep(seat, spine, injury, args.stop, args.step)
        summary["sweep"] = sweep
        summary["convergence"] = step_convergence(seat, spine, injury, args.stop, args.step, ref)

    pictures = draw(runs, sweep, out, args.docs)
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    print(f"\nwrote {out}/summary.json, results_*.csv and " + ", ".join(pictures))

    bad = {h: w for h, w in worst.items() if not w <= TOLERANCE}
    if bad:
        print(f"FAIL: hosts differ by more than {TOLERANCE} of a signal's peak: {bad}")
        return 1
    print(f"OK: every host agrees with {REFERENCE} to {max(worst.values()):.1e} of each "
          f"signal's peak (required {TOLERANCE})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Reproduces the 1968 viscoelastic spine paper through the packaged FMU, driven by fmpy.

    .venv/bin/python examples/paper.py [--fmi 2.0|3.0] [--quick] [--cells N]

Writes PNGs and summary.json under target/examples/paper/ and prints:
- the wave-speed arithmetic of the paper, read back from the FMU's calculated parameters and
  shown in the paper's units through the display units the model description declares;
- ramp responses at 4.5 g and 10 g, elastic and Maxwell rods (the paper's Figs. 2, 4, 5), and a
  long "complete input" run (Fig. 8);
- the dynamic load factor (peak head acceleration / plateau) over rise time, E and viscosity, with
  the answer to whether a linear Maxwell rod with a free end can exceed 2 under a ramp;
- x-t maps of the stress for the 4.5 g and 10 g ramps with the FMU's peak compressive stress,
  its position and time marked;
- the Maxwell rod's creep under a sustained plateau beside the elastic rod.

The paper gives neither its rise times nor Fig. 8's input: the ones used here are our choice and
are labelled as such.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from spine import (
    DENSITY,
    G,
    LENGTH,
    STATIONS,
    VISCOSITY,
    YOUNGS_MODULUS,
    Spine,
    fig_setup,
    output_dir,
    ramp,
)

#: Our choices (the paper does not state them).
RISE = 0.05  # s, for both the 4.5 g and the 10 g ramp
LEVELS_G = (4.5, 10.0)
STOP = 0.3
#: Fig. 8's "complete input", our choice: a sled-like trapezoid at 4.5 g.
COMPLETE = [(0.0, 0.0), (0.05, 4.5 * G), (0.20, 4.5 * G), (0.25, 0.0)]
COMPLETE_STOP = 0.6

ANSWER = """\
Can a linear Maxwell rod with a free end exceed a dynamic load factor of 2 under a ramp? No.
  The acceleration obeys the telegraph equation a_tt + (E/eta) a_t = c^2 a_xx, with a(0,t) = a0(t)
  at the hip and a_x(L,t) = 0 at the free head (sigma = 0 there, so v_x = sigma_t/E + sigma/eta = 0).
  On a half-line the transfer function from the base to the distance x is
  exp(-(x/c) sqrt(s (s + E/eta))): its inverse, the telegraph kernel
  exp(-k x/c) delta(t - x/c) + exp(-k t) k (x/c) I1(k r)/r, r = sqrt(t^2 - x^2/c^2), k = E/(2 eta),
  is positive with unit mass (the transfer function is 1 at s = 0) and a semigroup in x. So the
  half-line step response S(x,t) lies in [0, 1], rises with t and falls with x. Images at the free
  end give the head's step response H(t) = 2 sum_n (-1)^n S((2n+1)L, t): an alternating sum of
  non-increasing non-negative terms lies between 0 and its first term, so 0 <= H(t) <= 2 S(L,t) < 2.
  A ramp (any monotone rise from 0 to A) is a positive mixture of delayed steps,
  a_head(t) = integral H(t - s) da0(s) <= A sup H, hence a_head < 2A for every E, eta, rise time.
  The elastic rod (eta -> infinity, S = step) gives 2 sum (-1)^n a0(t - (2n+1)L/c) <= 2A, reaching
  2A exactly when the rise time is at most 2L/c. Exceeding 2 needs what the linear model with an
  ideal ramp lacks: an input that overshoots its plateau (the paper's measured inputs did), or a
  nonlinear (strain-rate dependent) material."""


def run_wave_speeds(versions) -> dict:
    """The paper's arithmetic, in its units through the model description's display units."""
    out = {}
    for version in versions:
        with Spine(version) as spine:
            lbf = spine.units("youngsModulus")
            slug = spine.units("density")
            ft = spine.units("length")
            fts = spine.units("waveSpeed")
            sec = spine.units("waveTravelTime")
            rows = []
            for e_lbf in (3.6e4, 2.5e4):
                params = dict(
                    youngsModulus=float(lbf.from_(e_lbf, "lbf/ft2")),
                    density=float(slug.from_(3.6, "slug/ft3")),
                    length=float(ft.from_(2.5, "ft")),
                )
                calc = spine.calculated(**params)
                rows.append(
                    {
                        "E_lbf_ft2": e_lbf,
                        "youngsModulus_Pa": params["youngsModulus"],
                        "waveSpeed_m_s": calc["waveSpeed"],
                        "waveSpeed_ft_s": float(fts.to(calc["waveSpeed"], "ft/s")),
                        "waveTravelTime_s": calc["waveTravelTime"],
                        "waveTravelTime_ms": float(sec.to(calc["waveTravelTime"], "ms")),
                        "internalStepSize_s": calc["internalStepSize"],
                    }
                )
            out[version] = rows
    print("Wave speed (paper: 3.6 slug/ft3, 2.5 ft; FMU calculated parameters in display units)")
    for version, rows in out.items():
        for r in rows:
            print(
                f"  FMI {version}: E = {r['E_lbf_ft2']:.3g} lbf/ft2 ({r['youngsModulus_Pa']:.4g} Pa)"
                f" -> waveSpeed = {r['waveSpeed_ft_s']:.4g} ft/s, waveTravelTime ="
                f" {r['waveTravelTime_s']:.4g} s ({r['waveTravelTime_ms']:.4g} ms)"
            )
    return out


def run_ramps(spine, plt, out, cells) -> dict:
    """Figs. 2, 4, 5: head acceleration against the input, elastic and Maxwell, 4.5 g and 10 g."""
    summary = {}
    fig, axes = plt.subplots(1, 2, figsize=(9, 4.2), sharey=False)
    for ax, level in zip(axes, LEVELS_G):
        plateau = level * G
        corners = ramp(plateau, RISE)
        for material, style in (("Elastic", "--"), ("Maxwell", "-")):
            r = spine.simulate(
                corners,
                STOP,
                dt=0.5e-3,
                outputs=("headAcceleration", "peakHeadAcceleration", "peakHeadAccelerationTime"),
                material=material,
                cells=cells,
            )
            peak = r["peakHeadAcceleration"][-1]
            summary[f"{level:g}g_{material}"] = {
                "peak_g": peak / G,
                "dlf": peak / plateau,
                "peak_time_s": r["peakHeadAccelerationTime"][-1],
            }
            ax.plot(
                r["time"] * 1e3,
                r["headAcceleration"] / G,
                style,
                label=f"head, {material.lower()} (peak {peak / G:.2f} g)",
            )
        ax.plot(r["time"] * 1e3, r["baseAcceleration"] / G, "k:", label="hip input")
        ax.set_title(f"{level:g} g ramp, rise {RISE * 1e3:.0f} ms (rise: our choice)", fontsize=10)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("acceleration [g]")
        # Below the axes: inside, any corner covers a curve.
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2)
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"Head response to ramp inputs (E = 2.5e4 lbf/ft2, viscosity = 1e6 P, N = {cells})",
    )
    fig.tight_layout()
    fig.savefig(out / "ramps.png")
    plt.close(fig)

    # Fig. 8: a complete input (our choice), run long.
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for material, style in (("Elastic", "--"), ("Maxwell", "-")):
        r = spine.simulate(COMPLETE, COMPLETE_STOP, dt=1e-3, material=material, cells=cells)
        ax.plot(r["time"] * 1e3, r["headAcceleration"] / G, style, label=f"head, {material.lower()}")
    ax.plot(r["time"] * 1e3, r["baseAcceleration"] / G, "k:", label="hip input (our choice)")
    ax.set_title("Complete input: 4.5 g trapezoid, 50 ms rise, 150 ms hold, 50 ms fall (our choice)")
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("acceleration [g]")
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "complete.png")
    plt.close(fig)
    return summary


def peak_dlf(spine, rise, stop, cells, **params) -> float:
    """DLF from the FMU's own peak tracking (on its internal grid), so coarse steps suffice."""
    corners = ramp(1.0, rise)
    r = spine.simulate(
        corners, stop, dt=max(stop / 40, 1e-4), outputs=("peakHeadAcceleration",), cells=cells,
        **params,
    )
    return float(r["peakHeadAcceleration"][-1])


def run_dlf(spine, plt, out, cells, quick) -> dict:
    """The dynamic load factor over rise time, E and viscosity; the check of the bound 2."""
    T = LENGTH / np.sqrt(YOUNGS_MODULUS / DENSITY)
    rises_ms = np.linspace(0.0, 200.0, 11 if quick else 41)
    curves = [
        ("elastic, E = 2.5e4 lbf/ft2", dict(material="Elastic")),
        ("elastic, E = 3.6e4 lbf/ft2", dict(material="Elastic", youngsModulus=1.7237e6)),
        ("Maxwell, 1e7 P", dict(material="Maxwell", viscosity=1e6)),
        ("Maxwell, 1e6 P (paper)", dict(material="Maxwell", viscosity=1e5)),
        ("Maxwell, 1e6 P, E = 3.6e4 lbf/ft2", dict(material="Maxwell", viscosity=1e5, youngsModulus=1.7237e6)),
        ("Maxwell, 1e5 P", dict(material="Maxwell", viscosity=1e4)),
    ]
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.0))
    ax = axes[0]
    for label, params in curves:
        d = [peak_dlf(spine, y * 1e-3, y * 1e-3 + 0.3, cells, **params) for y in rises_ms]
        ax.plot(rises_ms, d, "-o", ms=2, label=label)
    ax.axhline(2.0, color="k", lw=0.8)
    ax.set_xlabel("rise time [ms]")
    ax.set_ylabel("peak head / plateau")
    ax.set_title("Dynamic load factor of a ramp input")
    # Below the axes: the curves fill the plot.
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    ax.set_ylim(0.9, 2.1)
    ax.grid(alpha=0.3)

    # The bound, checked over a wide dimensionless grid: rise / travel time and k T = E T /(2 eta),
    # from nearly elastic to heavily damped, down to a step input (rise 0).
    ratios = np.array([0.0, 0.01, 0.1, 0.5, 1.0, 2.0, 4.0] if quick else
                      [0.0, 0.001, 0.01, 0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0])
    kts = np.array([1e-4, 1e-2, 0.3, 3.0, 30.0] if quick else
                   [1e-5, 1e-4, 1e-3, 1e-2, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0])
    grid = np.empty((len(kts), len(ratios)))
    elastic = np.empty(len(ratios))
    for j, ratio in enumerate(ratios):
        stop = ratio * T + 16 * T
        elastic[j] = peak_dlf(spine, ratio * T, stop, cells, material="Elastic")
        for i, kt in enumerate(kts):
            eta = YOUNGS_MODULUS * T / (2 * kt)
            grid[i, j] = peak_dlf(spine, ratio * T, stop, cells, material="Maxwell", viscosity=eta)
    ax = axes[1]
    mesh = ax.pcolormesh(np.arange(len(ratios) + 1), np.arange(len(kts) + 1), grid,
                         cmap="viridis", vmin=0.0, vmax=2.0)
    ax.set_xticks(np.arange(len(ratios)) + 0.5, [f"{r:g}" for r in ratios], fontsize=9, rotation=60)
    ax.set_yticks(np.arange(len(kts)) + 0.5, [f"{k:g}" for k in kts], fontsize=9)
    ax.set_xlabel("rise time / wave travel time L/c")
    ax.set_ylabel("damping k L/c = E L / (2 c eta)")
    ax.set_title(f"Maxwell rod: max over grid {grid.max():.6f} (< 2)")
    fig.colorbar(mesh, ax=ax, label="dynamic load factor")
    fig.tight_layout()
    fig.savefig(out / "dlf.png")
    plt.close(fig)

    # The grid's largest values are not an artefact of N: the same points on finer grids.
    refined = []
    for ratio, kt in ((0.0, 1e-4), (0.0, 1e-2), (1.0, 0.1)):
        eta = YOUNGS_MODULUS * T / (2 * kt)
        values = [peak_dlf(spine, ratio * T, ratio * T + 16 * T, n, material="Maxwell",
                           viscosity=eta) for n in (cells, 4 * cells)]
        refined.append(dict(rise_over_T=ratio, kT=kt, cells=[cells, 4 * cells], dlf=values))

    # What does exceed 2: the same rod with an input that overshoots its plateau by 10 %.
    over = spine.simulate(
        [(0.0, 0.0), (T, 1.1), (1.5 * T, 1.0)], 0.3, dt=1e-3, outputs=("peakHeadAcceleration",),
        cells=cells, material="Maxwell", viscosity=1e6,
    )
    result = {
        "maxwell_grid_max": float(grid.max()),
        "maxwell_grid_min": float(grid.min()),
        "elastic_max": float(elastic.max()),
        "elastic_short_rise_min": float(elastic[ratios <= 2.0].min()),
        "elastic_long_rise_max": float(elastic[ratios > 2.0].max()) if (ratios > 2.0).any() else None,
        "overshoot_input_dlf": float(over["peakHeadAcceleration"][-1]),
        "rise_over_T": ratios.tolist(),
        "kT": kts.tolist(),
        "runs": int(grid.size + elastic.size),
        "refined": refined,
    }
    print("Dynamic load factor (peak head / plateau):")
    print(f"  elastic rod, rise <= 2 L/c: {result['elastic_short_rise_min']:.6f} .. "
          f"{result['elastic_max']:.6f}; rise > 2 L/c: max {result['elastic_long_rise_max']:.6f}")
    print(f"  Maxwell rod over {grid.size} runs (rise/T {ratios.min():g}..{ratios.max():g},"
          f" kT {kts.min():g}..{kts.max():g}): {grid.min():.6f} .. {grid.max():.6f}")
    for r in refined:
        print(f"  rise/T {r['rise_over_T']:g}, kT {r['kT']:g}: N = {r['cells'][0]} -> "
              f"{r['dlf'][0]:.6f}, N = {r['cells'][1]} -> {r['dlf'][1]:.6f}")
    print(f"  Maxwell rod (1e7 P), input overshooting 10 % at the end of its ramp: "
          f"{result['overshoot_input_dlf']:.4f}")
    print(ANSWER)
    return result


def run_stress_maps(spine, plt, out, cells) -> dict:
    """x-t maps of the stress (stations x = 0 .. L) with the FMU's peak marked."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    kpa = spine.units("peakCompressiveStress")
    summary = {}
    for ax, level in zip(axes, LEVELS_G):
        r = spine.simulate(
            ramp(level * G, RISE), STOP, dt=1e-3, stress=True, cells=cells,
            outputs=("peakCompressiveStress", "peakStressPosition", "peakStressTime", "peakStrain"),
        )
        x = np.linspace(0.0, LENGTH, STATIONS)
        s = kpa.to(r["stress"], "kPa")
        lim = np.abs(s).max()
        # Lengths in mm in every figure of this example (the creep figure's compression too).
        mesh = ax.pcolormesh(r["time"] * 1e3, x * 1e3, s.T, cmap="RdBu", vmin=-lim, vmax=lim,
                             shading="nearest")
        peak = r["peakCompressiveStress"][-1]
        pos = r["peakStressPosition"][-1]
        when = r["peakStressTime"][-1]
        ax.plot(when * 1e3, pos * 1e3, "k*", ms=12)
        ax.annotate(f"peak {kpa.to(peak, 'kPa'):.1f} kPa\nx = {pos * 1e3:.0f} mm,"
                    f" t = {when * 1e3:.1f} ms", (when * 1e3, pos * 1e3),
                    xytext=(8, 8), textcoords="offset points", fontsize=9,
                    bbox=dict(fc="w", alpha=0.8))
        ax.set_title(f"stress, {level:g} g ramp, rise {RISE * 1e3:.0f} ms (Maxwell)", fontsize=10)
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("distance from hip [mm]")
        fig.colorbar(mesh, ax=ax, label="stress [kPa] (negative: compression)")
        summary[f"{level:g}g"] = {
            "peakCompressiveStress_Pa": peak,
            "peakStressPosition_m": pos,
            "peakStressTime_s": when,
            "map_min_Pa": float(r["stress"].min()),
            "peakStrain": float(r["peakStrain"][-1]),
            # The FMU's validityExceeded with the default strainLimit (this reader takes Reals).
            "validityExceeded": bool(r["peakStrain"][-1] > 0.1),
        }
    fig.tight_layout()
    fig.savefig(out / "stress_xt.png")
    plt.close(fig)
    for k, v in summary.items():
        print(f"Stress, {k} ramp: peak compressive {v['peakCompressiveStress_Pa'] / 1e3:.2f} kPa at "
              f"x = {v['peakStressPosition_m']:.3f} m, t = {v['peakStressTime_s'] * 1e3:.1f} ms; "
              f"peak total strain {v['peakStrain']:.3f} "
              f"({'outside' if v['validityExceeded'] else 'within'} the small-strain range)")
    return summary


def run_creep(spine, plt, out, cells, quick) -> dict:
    """Limits of the model: a Maxwell rod has no static stiffness and creeps under a plateau."""
    stop = 1.0 if quick else 3.0
    plateau = 4.5 * G
    fig, ax = plt.subplots(figsize=(7, 3.2))
    summary = {}
    for material, style in (("Elastic", "--"), ("Maxwell", "-")):
        r = spine.simulate(ramp(plateau, RISE), stop, dt=5e-3, outputs=("spineCompression",),
                           material=material, cells=cells)
        ax.plot(r["time"], r["spineCompression"] * 1e3, style, label=material.lower())
        summary[material] = float(r["spineCompression"][-1])
    static = DENSITY * plateau * LENGTH**2 / (2 * YOUNGS_MODULUS)
    rate = DENSITY * plateau * LENGTH**2 / (2 * VISCOSITY)
    ax.axhline(static * 1e3, color="g", lw=0.8, label=f"elastic static {static * 1e3:.1f} mm")
    ax.axhline(0.1 * LENGTH * 1e3, color="r", lw=0.8, label="10 % mean strain (validity limit)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("spine compression [mm]")
    ax.set_title("Sustained 4.5 g: the Maxwell rod creeps (no static stiffness)", fontsize=9)
    ax.legend(fontsize=9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "creep.png")
    plt.close(fig)
    summary.update(stop_s=stop, elastic_static_m=static, maxwell_creep_rate_m_s=rate)
    print(f"Creep after {stop:g} s at 4.5 g: elastic {summary['Elastic'] * 1e3:.1f} mm (static "
          f"{static * 1e3:.1f} mm), Maxwell {summary['Maxwell'] * 1e3:.0f} mm (creep rate "
          f"rho A L^2/(2 eta) = {rate * 1e3:.0f} mm/s)")
    return summary


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmi", default="2.0", choices=("2.0", "3.0"),
                        help="FMU version for the simulations (the wave speeds use both)")
    parser.add_argument("--quick", action="store_true", help="smaller DLF grid, shorter creep run")
    parser.add_argument("--cells", type=int, default=100)
    args = parser.parse_args(argv)
    plt = fig_setup()
    out = output_dir("paper")
    start = time.perf_counter()
    summary = {"fmi": args.fmi, "cells": args.cells, "rise_s": RISE}
    summary["wave_speeds"] = run_wave_speeds(("2.0", "3.0"))
    with Spine(args.fmi) as spine:
        summary["ramps"] = run_ramps(spine, plt, out, args.cells)
        summary["dlf"] = run_dlf(spine, plt, out, args.cells, args.quick)
        summary["stress"] = run_stress_maps(spine, plt, out, args.cells)
        summary["creep"] = run_creep(spine, plt, out, args.cells, args.quick)
    summary["answer"] = ANSWER
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    print(f"Wrote {out}/ramps.png, complete.png, dlf.png, stress_xt.png, creep.png, summary.json "
          f"in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()

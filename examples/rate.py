"""The strain-rate dependent viscosity (issue 17) against the paper's findings: fits the linear
Maxwell rod to the head response of the rod with the Cross-law dashpot.

    .venv/bin/python examples/rate.py [--fmi 2.0|3.0] [--cells 100] [--quick] [--docs]

The "measurement" is the FMU's Maxwell rod with rateDependentViscosity (viscosity 1e5 Pa s at rate
zero, halved at a dashpot strain rate of HALF_RATE, exponent EXPONENT: our choices; E the paper's
start value) on ideal ramps of several levels and onset rates. To each response the linear
Maxwell rod is fitted as the paper fitted its tests: (E, viscosity) minimising the area between
the curves over the area under the "measured" one (examples/fit.py, the same Fitter).
Two questions, with the numbers whatever they are:
- Fig. 7: does the fitted linear viscosity fall with the onset rate (at each level)?
- Discussion (2): does the first peak of the head acceleration relative to the second rise with
  the level, and does the fitted linear rod fall increasingly short of the first peak?
Writes rate.json and rate_fits.png, rate_peaks.png under target/examples/rate/ (with --docs also
docs/img/).
"""

from __future__ import annotations

import argparse
import json
import shutil
import time
from pathlib import Path

import numpy as np

from fit import Fitter
from spine import G, Spine, fig_setup, output_dir, ramp

REPO = Path(__file__).resolve().parents[1]
#: The nonlinear rod (our choices; the paper gives no law).
HALF_RATE = 1.0  # 1/s
EXPONENT = 0.5
VISCOSITY0 = 1e5  # Pa s
YOUNGS = 1.197e6  # Pa
STOP = 0.4
DT = 1e-3
#: The rise of the series over the level alone (at a fixed onset rate the rise grows with the
#: level, which moves the peaks even in a linear rod).
FIXED_RISE = 0.02
#: The Maxwell rod creeps without bound under the held plateau, past the FMU's default small-strain
#: limit of 0.1 within these runs (the paper's fits did the same): the limit is raised so that
#: the FMU's log stays quiet, and the peak strain is reported instead.
STRAIN_LIMIT = 1e3


def nonlinear(spine, corners, cells):
    """The rate-dependent rod's head acceleration every DT up to STOP."""
    t = np.round(np.arange(0.0, STOP + DT / 2, DT), 12)
    grid = np.unique(np.concatenate([t, [c for c, _ in corners if 0.0 < c < STOP]]))
    r = spine.simulate(corners, STOP, times=grid, outputs=("headAcceleration", "peakStrain"),
                       material="Maxwell", cells=cells, youngsModulus=YOUNGS,
                       viscosity=VISCOSITY0, rateDependentViscosity=True,
                       halfViscosityStrainRate=HALF_RATE, viscosityRateExponent=EXPONENT,
                       strainLimit=STRAIN_LIMIT)
    strain = float(np.interp(0.3, r["time"], r["peakStrain"]))
    return t, np.interp(t, r["time"], r["headAcceleration"]), strain


def peaks(t, a, plateau):
    """The first peak and the later one of the head acceleration `a`, as [(time, value), ...]:
    the first is the largest value of the first swing above the plateau (up to where `a` falls
    below the plateau again), the later one the largest value after that. The heavily damped
    response has small ripples on its first swing, which a search for local maxima would take
    for peaks. Empty where `a` never reaches the plateau; one entry where it never falls back."""
    above = np.nonzero(a >= plateau)[0]
    if len(above) == 0:
        return []
    i1 = above[0]
    below = np.nonzero(a[i1:] < plateau)[0]
    j = i1 + below[0] if len(below) else len(a)
    k = i1 + int(np.argmax(a[i1:j]))
    out = [(float(t[k]), float(a[k]))]
    if j < len(a):
        m = j + int(np.argmax(a[j:]))
        out.append((float(t[m]), float(a[m])))
    return out


def one_case(spine, level, rate, cells, rise=None):
    plateau = level * G
    rise = level / rate if rise is None else rise
    corners = ramp(plateau, rise)
    t, head, strain = nonlinear(spine, corners, cells)
    fitter = Fitter(spine, t, corners, head, cells=cells)
    fitter.fixed["strainLimit"] = STRAIN_LIMIT
    e, eta, err = fitter.fit(start=(YOUNGS, VISCOSITY0))
    model = fitter.model(e, eta)
    pn, pl = peaks(t, head, plateau), peaks(t, model, plateau)
    row = dict(level_g=level, onset_g_s=level / rise, rise_s=rise, youngsModulus=e, viscosity=eta,
               area_error=err, runs=fitter.runs, peak_strain_by_0_3_s=strain,
               peaks_nonlinear=pn, peaks_fit=pl)
    if len(pn) == 2:
        row["first_over_second_nonlinear"] = pn[0][1] / pn[1][1]
    if len(pl) == 2:
        row["first_over_second_fit"] = pl[0][1] / pl[1][1]
    if pn and pl:
        row["first_peak_shortfall_of_fit"] = (pn[0][1] - pl[0][1]) / pn[0][1]
        row["first_peak_over_plateau_nonlinear"] = pn[0][1] / plateau
        row["first_peak_over_plateau_fit"] = pl[0][1] / plateau
    return row, (t, head, model)


def figures(rows, curves, levels, rates, out, plt):
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    for level in levels:
        sel = [r for r in rows if r["level_g"] == level and r["series"] == "onset"]
        x = [r["onset_g_s"] for r in sel]
        axes[0].plot(x, [r["viscosity"] * 10 for r in sel], "-o", ms=3, label=f"{level:g} g")
        axes[1].plot(x, [r["youngsModulus"] / 47.880 for r in sel], "-o", ms=3,
                     label=f"{level:g} g")
    axes[0].axhline(VISCOSITY0 * 10, color="k", lw=0.8, label="rate-zero viscosity")
    axes[0].set_ylabel("fitted linear viscosity [P]")
    axes[0].set_yscale("log")
    axes[0].set_title("Fitted viscosity against onset rate (cf. Fig. 7)", fontsize=9)
    axes[1].axhline(YOUNGS / 47.880, color="k", lw=0.8, label="the rod's E")
    axes[1].set_ylabel("fitted E [lbf/ft2]")
    axes[1].set_title("Fitted E against onset rate (cf. Fig. 6)", fontsize=9)
    for ax in axes:
        ax.set_xlabel("onset rate [g/s]")
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Linear Maxwell fits (the paper's area error) to the Cross-law rod: viscosity "
                 f"{VISCOSITY0 * 10:g} P at rate 0, half at {HALF_RATE:g} /s, exponent "
                 f"{EXPONENT:g}", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "rate_fits.png")
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    fixed = [r for r in rows if r["series"] == "fixed rise" and "first_over_second_nonlinear" in r]
    axes[0].plot([r["level_g"] for r in fixed], [r["first_over_second_nonlinear"] for r in fixed],
                 "-^", color="k", ms=4, label=f"rise {FIXED_RISE * 1e3:g} ms, Cross-law rod")
    fits = [r for r in fixed if "first_over_second_fit" in r]
    axes[0].plot([r["level_g"] for r in fits], [r["first_over_second_fit"] for r in fits], "^--",
                 mfc="none", color="k", label=f"rise {FIXED_RISE * 1e3:g} ms, linear fit")
    for rate in rates:
        sel = [r for r in rows if r["series"] == "onset" and r["onset_g_s"] == rate
               and "first_over_second_nonlinear" in r]
        x = [r["level_g"] for r in sel]
        (line,) = axes[0].plot(x, [r["first_over_second_nonlinear"] for r in sel], "-o", ms=3,
                               label=f"{rate:g} g/s, Cross-law rod")
        fits = [r for r in sel if "first_over_second_fit" in r]
        axes[0].plot([r["level_g"] for r in fits], [r["first_over_second_fit"] for r in fits],
                     "s--", mfc="none", color=line.get_color(), label=f"{rate:g} g/s, linear fit")
    axes[0].set_xlabel("plateau [g]")
    axes[0].set_ylabel("first peak / later peak")
    axes[0].set_title("Head acceleration: first peak over the later one (cf. discussion (2))",
                      fontsize=9)
    key = max(k for k in curves if k[1] != "fixed rise")
    t, head, model = curves[key]
    axes[1].plot(t * 1e3, head / G, "-", lw=1.2, label="Cross-law rod")
    axes[1].plot(t * 1e3, model / G, "--", lw=1, label="fitted linear Maxwell rod")
    axes[1].set_xlabel("time [ms]")
    axes[1].set_ylabel("head acceleration [g]")
    axes[1].set_title(f"{key[0]:g} g at {key[1]:g} g/s", fontsize=9)
    for ax in axes:
        ax.legend(fontsize=6)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "rate_peaks.png")
    plt.close(fig)


def trend(rows, levels, rates):
    """Whether the fitted viscosity falls with the onset rate at every level, and whether the
    first-over-second peak ratio rises with the level at every onset rate."""
    onset = [r for r in rows if r["series"] == "onset"]
    falls = {}
    for level in levels:
        v = [r["viscosity"] for r in onset if r["level_g"] == level]
        falls[level] = bool(all(b < a for a, b in zip(v, v[1:])))
    rises = {}
    series = [(f"{rate:g} g/s", [r for r in onset if r["onset_g_s"] == rate]) for rate in rates]
    series.append((f"rise {FIXED_RISE * 1e3:g} ms",
                   [r for r in rows if r["series"] == "fixed rise"]))
    for name, sel in series:
        v = [r.get("first_over_second_nonlinear") for r in sel]
        rises[name] = (v, bool(None not in v and all(b > a for a, b in zip(v, v[1:]))))
    return falls, rises


def shortfall_series(rows, rates):
    """The rows of each onset rate, then those of the fixed rise, each over the levels."""
    onset = [r for r in rows if r["series"] == "onset"]
    out = [(f"{rate:g} g/s", [r for r in onset if r["onset_g_s"] == rate]) for rate in rates]
    out.append((f"rise {FIXED_RISE * 1e3:g} ms", [r for r in rows if r["series"] == "fixed rise"]))
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmi", default="2.0", choices=("2.0", "3.0"))
    parser.add_argument("--cells", type=int, default=100)
    parser.add_argument("--quick", action="store_true", help="two levels and two onset rates")
    parser.add_argument("--docs", action="store_true", help="also write the pictures to docs/img/")
    args = parser.parse_args(argv)
    levels = [4.5, 10.0] if args.quick else [4.5, 8.0, 12.0]
    rates = [100.0, 400.0] if args.quick else [100.0, 200.0, 400.0]
    plt = fig_setup()
    out = output_dir("rate")
    begin = time.perf_counter()
    rows, curves = [], {}
    with Spine(args.fmi) as spine:
        cases = [(lv, rt, None, "onset") for lv in levels for rt in rates]
        cases += [(lv, lv / FIXED_RISE, FIXED_RISE, "fixed rise") for lv in levels]
        total = len(cases)
        for k, (level, rate, rise, series) in enumerate(cases):
            row, curve = one_case(spine, level, rate, args.cells, rise)
            row["series"] = series
            rows.append(row)
            curves[(level, rate if series == "onset" else series)] = curve
            ratio = row.get("first_over_second_nonlinear", float("nan"))
            fit_ratio = row.get("first_over_second_fit", float("nan"))
            print(f"[{k + 1}/{total}] {level:4.1f} g at {rate:3.0f} g/s ({series}): fitted E "
                  f"{row['youngsModulus']:.4g} Pa, viscosity {row['viscosity']:.4g} Pa s "
                  f"(area error {row['area_error']:.2%}, {row['runs']} runs); first/later "
                  f"peak {ratio:.3f} (linear fit {fit_ratio:.3f}), the fit's first peak short by "
                  f"{row.get('first_peak_shortfall_of_fit', float('nan')):+.2%}; peak strain by "
                  f"0.3 s {row['peak_strain_by_0_3_s']:.3f} "
                  f"[{time.perf_counter() - begin:.0f} s]", flush=True)
    falls, rises = trend(rows, levels, rates)
    for level, ok in falls.items():
        v = [r["viscosity"] for r in rows if r["level_g"] == level and r["series"] == "onset"]
        print(f"Fig. 7 at {level:g} g: fitted viscosity {' -> '.join(f'{x:.3g}' for x in v)} Pa s "
              f"over {', '.join(f'{r:g}' for r in rates)} g/s: "
              f"{'falls' if ok else 'does not fall throughout'} with the onset rate")
    for name, (v, ok) in rises.items():
        text = " -> ".join("none" if x is None else f"{x:.3f}" for x in v)
        print(f"Discussion (2) at {name}: first/later peak {text} over "
              f"{', '.join(f'{lv:g}' for lv in levels)} g: "
              f"{'rises' if ok else 'does not rise throughout'} with the level")
    for name, sel in shortfall_series(rows, rates):
        v = [r.get("first_peak_shortfall_of_fit", float("nan")) for r in sel]
        print(f"  the linear fit's first peak below the Cross-law rod's at {name}: "
              f"{' -> '.join(f'{x:+.2%}' for x in v)} over "
              f"{', '.join(f'{lv:g}' for lv in levels)} g")
    figures(rows, curves, levels, rates, out, plt)
    summary = dict(half_rate=HALF_RATE, exponent=EXPONENT, viscosity0=VISCOSITY0,
                   youngsModulus=YOUNGS, cells=args.cells, fmi=args.fmi, rows=rows,
                   viscosity_falls_with_onset=falls,
                   first_over_second_rises_with_level={k: ok for k, (_, ok) in rises.items()})
    (out / "rate.json").write_text(json.dumps(summary, indent=1, default=float))
    if args.docs:
        for name in ("rate_fits.png", "rate_peaks.png"):
            shutil.copy(out / name, REPO / "docs" / "img" / name)
    print(f"Wrote {out}/{{rate.json, rate_fits.png, rate_peaks.png}} in "
          f"{time.perf_counter() - begin:.1f} s")


if __name__ == "__main__":
    main()

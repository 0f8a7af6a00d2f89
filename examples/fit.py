"""Fits E and the viscosity of the Maxwell rod to measured head acceleration, as the paper did.

    .venv/bin/python examples/fit.py [--csv FILE] [--fmi 2.0|3.0] [--quick] [--bootstrap N]

The error of a fit is the paper's: the area between the model's and the measured head-acceleration
curves divided by the area under the measured curve. It is minimised over (E, viscosity) with the
measured base acceleration as the FMU's input (piecewise linear between the samples: exact with
FMI 2.0 input derivatives): first a coarse scan of E and viscosity around the paper's starting
values (E = 3.6e4 lbf/ft2, viscosity 1e6 P), then Nelder-Mead in (ln E, ln viscosity).

With --csv FILE (columns time [s], baseAcceleration [m/s2], headAcceleration [m/s2], time starting
at 0 with the spine at rest) it fits that file. Without it, it demonstrates the method on data the
FMU generates from known constants (written to target/examples/fit/synthetic.csv and read back):
- clean data: the constants are recovered (to well within 1 %);
- 1 % noise (of the plateau, fixed seed): the constants with an uncertainty. The error measure is
  an L1 norm, so the fit is a least-absolute-deviations estimate; its asymptotic covariance is
  (1/(2 f(0)))^2 (J^T J)^-1, J the model's sensitivity to (ln E, ln viscosity) at the fit and f(0)
  the noise density at zero (for Gaussian noise 1/(2 f(0)) = sigma sqrt(pi/2), sigma estimated from
  the residuals). A parametric bootstrap (refits to the fitted curve plus fresh noise of that
  sigma) checks it, and so do fits over other noise seeds (--seeds);
- a 10 % overshoot at the end of the input ramp: fitted once with the measured input (no bias) and
  once with the ideal ramp the paper's program assumed, which biases the constants;
- a family over plateau and onset rate (the paper's Figs. 6 and 7): each case with noise and an
  overshoot growing with the level (our model of the paper's remark that the ramp became less
  reliable as the level increased), fitted with the ideal ramp and with the measured input.
Writes fit.json, overlay.png, family.png (with --csv: csv_fit.json, csv_overlay.png) under
target/examples/fit/.
"""

from __future__ import annotations

import argparse
import csv
import json
import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize
from tqdm import tqdm

from spine import DENSITY, G, LENGTH, Spine, fig_setup, output_dir, overshoot_ramp, ramp

#: The synthetic truth (our choice, away from the starting point).
E_TRUE = 1.35e6  # Pa (about 2.8e4 lbf/ft2)
ETA_TRUE = 1.5e5  # Pa s (1.5e6 P)
#: The paper's starting values.
E_START = 1.7237e6  # 3.6e4 lbf/ft2
ETA_START = 1e5  # 1e6 P
STOP = 0.3
DT = 1e-3
SEED = 1968
#: The overshoot returns to the plateau over this time (our choice).
SETTLE = 0.01


def area_error(model, measured, t) -> float:
    """Area between the curves over the area under the measured curve (the paper's error)."""
    return float(np.trapezoid(np.abs(model - measured), t) / np.trapezoid(np.abs(measured), t))


class Fitter:
    """Fits (E, viscosity) of a Maxwell rod to head acceleration sampled at times `t`."""

    def __init__(self, spine: Spine, t, corners, head, cells=100, length=LENGTH, density=DENSITY):
        self.spine = spine
        self.t = np.asarray(t, dtype=np.float64)
        self.corners = corners
        self.head = np.asarray(head, dtype=np.float64)
        # Corners of the input on the communication grid, so that every step's input is exact.
        inside = [c for c, _ in corners if 0.0 < c < self.t[-1]]
        self.grid = np.unique(np.concatenate([self.t, inside]))
        self.fixed = dict(material="Maxwell", cells=cells, length=length, density=density)
        self.runs = 0

    def model(self, e, eta):
        self.runs += 1
        r = self.spine.simulate(self.corners, self.grid[-1], times=self.grid,
                                youngsModulus=e, viscosity=eta, **self.fixed)
        return np.interp(self.t, r["time"], r["headAcceleration"])

    def error(self, p, head=None) -> float:
        e, eta = np.exp(p)
        return area_error(self.model(e, eta), self.head if head is None else head, self.t)

    def fit(self, start=(E_START, ETA_START), head=None, scan=True):
        """Returns (E, viscosity, error)."""
        p0 = np.log(start)
        if scan:
            # The error has a local minimum wherever the model's oscillation is a whole period
            # off, so find the basin on a coarse grid first.
            best = None
            for de in np.log(np.linspace(0.5, 1.5, 11)):
                for deta in np.log([0.2, 0.5, 1.0, 2.0, 5.0]):
                    p = p0 + (de, deta)
                    f = self.error(p, head)
                    if best is None or f < best[0]:
                        best = (f, p)
            p0 = best[1]
        res = minimize(self.error, p0, args=(head,), method="Nelder-Mead",
                       options=dict(xatol=1e-6, fatol=1e-10, maxiter=600,
                                    initial_simplex=[p0, p0 + (0.05, 0), p0 + (0, 0.2)]))
        e, eta = np.exp(res.x)
        return float(e), float(eta), float(res.fun)

    def uncertainty(self, e, eta, head=None):
        """Standard deviations of ln E and ln viscosity from the LAD asymptotics (see the
        module's doc), and the residuals' sigma."""
        head = self.head if head is None else head
        base = self.model(e, eta)
        resid = head - base
        h = 0.01
        cols = []
        for k in range(2):
            dp = np.zeros(2)
            dp[k] = h
            up = self.model(*np.exp(np.log([e, eta]) + dp))
            dn = self.model(*np.exp(np.log([e, eta]) - dp))
            cols.append((up - dn) / (2 * h))
        jac = np.column_stack(cols)
        sigma = float(np.std(resid, ddof=2))
        scale = sigma * np.sqrt(np.pi / 2)
        cov = scale**2 * np.linalg.inv(jac.T @ jac)
        return float(np.sqrt(cov[0, 0])), float(np.sqrt(cov[1, 1])), sigma, base

    def bootstrap(self, e, eta, sigma, n, seed=SEED, progress=True):
        """Parametric bootstrap: refits to the fitted curve plus fresh Gaussian noise of the
        residuals' sigma; returns the (n, 2) fits."""
        rng = np.random.default_rng(seed + 1)
        base = self.model(e, eta)
        fits = []
        for _ in tqdm(range(n), desc="bootstrap", unit="fit", leave=False, disable=not progress):
            fake = base + rng.normal(0.0, sigma, size=len(base))
            fe, feta, _ = self.fit(start=(e, eta), head=fake, scan=False)
            fits.append((fe, feta))
        return np.array(fits)


def synthesize(spine, corners, e=E_TRUE, eta=ETA_TRUE, noise=0.0, plateau=1.0, seed=SEED,
               cells=100):
    """Head acceleration the FMU gives for `corners`, sampled every DT, with Gaussian noise of
    `noise` times the plateau."""
    t = np.round(np.arange(0.0, STOP + DT / 2, DT), 12)
    grid = np.unique(np.concatenate([t, [c for c, _ in corners if 0.0 < c < STOP]]))
    r = spine.simulate(corners, STOP, times=grid, youngsModulus=e, viscosity=eta,
                       material="Maxwell", cells=cells)
    head = np.interp(t, r["time"], r["headAcceleration"])
    base = np.interp(t, r["time"], r["baseAcceleration"])
    if noise:
        head = head + np.random.default_rng(seed).normal(0.0, noise * plateau, size=len(t))
    return t, base, head


def write_csv(path: Path, t, base, head):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "baseAcceleration", "headAcceleration"])
        for row in zip(t, base, head):
            w.writerow([repr(float(x)) for x in row])


def read_csv(path: Path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    base = np.array([float(r["baseAcceleration"]) for r in rows])
    head = np.array([float(r["headAcceleration"]) for r in rows])
    if t[0] != 0.0 or np.any(np.diff(t) <= 0):
        raise SystemExit(f"{path}: time must start at 0 and increase")
    return t, base, head


def describe(spine, e, eta) -> str:
    lbf = spine.units("youngsModulus").to(e, "lbf/ft2")
    poise = spine.units("viscosity").to(eta, "poise")
    return f"E = {e:.5g} Pa ({lbf:.4g} lbf/ft2), viscosity = {eta:.5g} Pa s ({poise:.4g} P)"


def fit_csv(spine, path, args, out, plt):
    t, base, head = read_csv(path)
    fitter = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
    e, eta, err = fitter.fit()
    se, seta, sigma, model = fitter.uncertainty(e, eta)
    print(f"{path}: {describe(spine, e, eta)}, area error {err:.4%}")
    print(f"  1-sigma (LAD asymptotics): E {se:.2%}, viscosity {seta:.2%}; residual sigma "
          f"{sigma:.4g} m/s2")
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t * 1e3, head / G, ".", ms=2, label="measured head")
    ax.plot(t * 1e3, model / G, "-", label="fitted model")
    ax.plot(t * 1e3, base / G, "k:", label="measured input")
    ax.set_title(describe(spine, e, eta), fontsize=9)
    ax.set_xlabel("time [ms]")
    ax.set_ylabel("acceleration [g]")
    ax.legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "csv_overlay.png")
    result = dict(csv=str(path), youngsModulus=e, viscosity=eta, error=err,
                  rel_sd_youngsModulus=se, rel_sd_viscosity=seta)
    (out / "csv_fit.json").write_text(json.dumps(result, indent=1))


_BEGIN = time.perf_counter()


def stage(msg):
    """A progress line with the time since the start, shown at once even through a pipe."""
    print(f"[fit {time.perf_counter() - _BEGIN:5.1f} s] {msg}", flush=True)


def plot_fit(ax, t, head, model, base, model_label="fitted model", input_label="input"):
    ax.plot(t * 1e3, head / G, ".", ms=2, label="synthetic measured head")
    ax.plot(t * 1e3, model / G, "-", lw=1, label=model_label)
    ax.plot(t * 1e3, base / G, "k:", label=input_label)


def fit_clean(spine, args, out, ax, plateau, rise):
    """Clean data, through a CSV file as a user's data would come: the constants come back."""
    stage("1/4 clean data: fitting E and viscosity")
    t, base, head = synthesize(spine, ramp(plateau, rise), cells=args.cells)
    write_csv(out / "synthetic.csv", t, base, head)
    t, base, head = read_csv(out / "synthetic.csv")
    fitter = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
    begin = time.perf_counter()
    e, eta, err = fitter.fit()
    secs = time.perf_counter() - begin
    print(f"Clean: {describe(spine, e, eta)}; off by {e / E_TRUE - 1:+.2e}, "
          f"{eta / ETA_TRUE - 1:+.2e}; area error {err:.2e} ({fitter.runs} FMU runs, {secs:.1f} s)")
    plot_fit(ax, t, head, fitter.model(e, eta), base)
    ax.set_title(f"clean: E {e / E_TRUE - 1:+.1e}, visc. {eta / ETA_TRUE - 1:+.1e} off", fontsize=9)
    return dict(youngsModulus=e, viscosity=eta, error=err, runs=fitter.runs, seconds=secs,
                rel_err_youngsModulus=e / E_TRUE - 1, rel_err_viscosity=eta / ETA_TRUE - 1)


def noise_seeds(spine, args, plateau, rise):
    """Coverage: the same fit over other noise draws; how often does +-2 sigma hold the truth?"""
    draws, covered = [], 0
    for k in tqdm(range(args.seeds), desc="noise seeds", unit="fit", leave=False,
                  disable=args.no_progress):
        t, base, head = synthesize(spine, ramp(plateau, rise), noise=0.01, plateau=plateau,
                                   seed=SEED + 1000 + k, cells=args.cells)
        f = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
        fe, feta, _ = f.fit()
        sd_e, sd_eta, _, _ = f.uncertainty(fe, feta)
        z = np.log([fe / E_TRUE, feta / ETA_TRUE]) / [sd_e, sd_eta]
        covered += int(np.all(np.abs(z) < 2))
        draws.append(np.log([fe / E_TRUE, feta / ETA_TRUE]))
    spread = np.std(draws, axis=0, ddof=1)
    print(f"  over {args.seeds} other noise seeds: fits scatter by E {spread[0]:.3%}, viscosity "
          f"{spread[1]:.3%}; +-2 sigma covers the truth in {covered} of {args.seeds}")
    return dict(n=args.seeds, rel_sd_youngsModulus=float(spread[0]),
                rel_sd_viscosity=float(spread[1]), covered_2sigma=covered)


def fit_noisy(spine, args, ax, plateau, rise):
    """1 % noise: the constants with their uncertainty, checked by a bootstrap and other seeds."""
    stage("2/4 1 % noise: fitting, then the uncertainty"
          + (f", {args.bootstrap} bootstrap refits" if args.bootstrap else "")
          + (f", {args.seeds} noise seeds" if args.seeds else ""))
    t, base, head = synthesize(spine, ramp(plateau, rise), noise=0.01, plateau=plateau,
                               cells=args.cells)
    fitter = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
    e, eta, err = fitter.fit()
    se, seta, sigma, model = fitter.uncertainty(e, eta)
    noisy = dict(youngsModulus=e, viscosity=eta, error=err, rel_sd_youngsModulus=se,
                 rel_sd_viscosity=seta, residual_sigma=sigma, noise_sigma=0.01 * plateau,
                 z_youngsModulus=np.log(e / E_TRUE) / se, z_viscosity=np.log(eta / ETA_TRUE) / seta)
    noisy["covers_truth_2sigma"] = bool(abs(noisy["z_youngsModulus"]) < 2
                                        and abs(noisy["z_viscosity"]) < 2)
    print(f"1 % noise (seed {SEED}): {describe(spine, e, eta)}")
    print(f"  1-sigma (LAD asymptotics): E {se:.3%}, viscosity {seta:.3%}; truth at "
          f"{noisy['z_youngsModulus']:+.2f} and {noisy['z_viscosity']:+.2f} sigma; residual sigma "
          f"{sigma / plateau:.3%} of the plateau", flush=True)
    if args.bootstrap:
        fits = fitter.bootstrap(e, eta, sigma, args.bootstrap, progress=not args.no_progress)
        bs = np.std(np.log(fits), axis=0, ddof=1)
        noisy["bootstrap"] = dict(n=args.bootstrap, rel_sd_youngsModulus=float(bs[0]),
                                  rel_sd_viscosity=float(bs[1]))
        print(f"  parametric bootstrap ({args.bootstrap} refits): E {bs[0]:.3%}, viscosity "
              f"{bs[1]:.3%}", flush=True)
    if args.seeds:
        noisy["seeds"] = noise_seeds(spine, args, plateau, rise)
    plot_fit(ax, t, head, model, base)
    ax.set_title(f"1 % noise: E {e / E_TRUE - 1:+.2%} ± {se:.2%}, "
                 f"visc. {eta / ETA_TRUE - 1:+.1%} ± {seta:.1%}", fontsize=9)
    return noisy


def fit_overshoot(spine, args, ax, plateau, rise):
    """A 10 % overshoot at the end of the ramp, fitted with the measured input and the ideal one."""
    stage("3/4 10 % overshoot: fitting with the measured input and with the ideal ramp")
    over = overshoot_ramp(plateau, rise, 0.10, SETTLE)
    t, base, head = synthesize(spine, over, cells=args.cells)
    fitter = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
    e1, eta1, _ = fitter.fit()
    ideal = Fitter(spine, t, ramp(plateau, rise), head, cells=args.cells)
    e2, eta2, err2 = ideal.fit()
    print(f"10 % overshoot (settling in {SETTLE * 1e3:.0f} ms, our choice): fitted with the measured "
          f"input: E {e1 / E_TRUE - 1:+.1e}, viscosity {eta1 / ETA_TRUE - 1:+.1e} off")
    print(f"  fitted with the ideal ramp (as the paper): E biased {e2 / E_TRUE - 1:+.2%}, "
          f"viscosity {eta2 / ETA_TRUE - 1:+.2%}; area error {err2:.2%}")
    plot_fit(ax, t, head, ideal.model(e2, eta2), base, model_label="fit with ideal ramp",
             input_label="measured input (overshoot)")
    ax.plot(t * 1e3, np.interp(t, *zip(*ramp(plateau, rise))) / G,
            "c:", lw=0.8, label="ideal ramp")
    ax.set_title(f"10 % overshoot, ideal-ramp fit: E {e2 / E_TRUE - 1:+.1%}, "
                 f"visc. {eta2 / ETA_TRUE - 1:+.1%}", fontsize=9)
    return dict(measured_input=dict(youngsModulus=e1, viscosity=eta1),
                ideal_ramp=dict(youngsModulus=e2, viscosity=eta2, error=err2),
                bias_youngsModulus=e2 / E_TRUE - 1, bias_viscosity=eta2 / ETA_TRUE - 1)


def demo(spine, args, out, plt):
    plateau = 4.5 * G
    rise = 0.05
    summary = dict(truth=dict(youngsModulus=E_TRUE, viscosity=ETA_TRUE),
                   start=dict(youngsModulus=E_START, viscosity=ETA_START))
    fig, axes = plt.subplots(1, 3, figsize=(12, 4.6))
    print(f"Truth: {describe(spine, E_TRUE, ETA_TRUE)}; start: {describe(spine, E_START, ETA_START)}")
    summary["clean"] = fit_clean(spine, args, out, axes[0], plateau, rise)
    summary["noisy"] = fit_noisy(spine, args, axes[1], plateau, rise)
    summary["overshoot"] = fit_overshoot(spine, args, axes[2], plateau, rise)
    for ax in axes:
        ax.set_xlabel("time [ms]")
        ax.set_ylabel("acceleration [g]")
        # Below the axes: inside, the legend covers the curves.
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.18), ncol=2)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "overlay.png")
    plt.close(fig)

    summary["family"] = family(spine, args, out, plt)
    (out / "fit.json").write_text(json.dumps(summary, indent=1, default=float))


def family(spine, args, out, plt):
    """Figs. 6 and 7: fitted constants over plateau and onset rate."""
    levels = [4.5, 10.0] if args.quick else [4.5, 6.0, 8.0, 10.0, 12.0]
    rates = [100.0, 300.0] if args.quick else [100.0, 200.0, 400.0]
    stage(f"4/4 family: {len(levels) * len(rates)} cases, two fits each")
    rows = []
    for i, level in enumerate(levels):
        for j, rate in enumerate(rates):
            plateau = level * G
            rise = level / rate
            overshoot = 0.10 * level / 10.0
            corners = overshoot_ramp(plateau, rise, overshoot, SETTLE)
            t, base, head = synthesize(spine, corners, noise=0.01, plateau=plateau,
                                       seed=SEED + 100 * i + j, cells=args.cells)
            ideal = Fitter(spine, t, ramp(plateau, rise), head, cells=args.cells)
            e_i, eta_i, _ = ideal.fit()
            measured = Fitter(spine, t, list(zip(t, base)), head, cells=args.cells)
            e_m, eta_m, _ = measured.fit()
            rows.append(dict(level_g=level, onset_g_s=rate, overshoot=overshoot,
                             ideal=(e_i, eta_i), measured=(e_m, eta_m)))
            print(f"  family {level:4.1f} g, {rate:3.0f} g/s, overshoot {overshoot:.0%}: ideal-ramp "
                  f"fit E {e_i / E_TRUE - 1:+.1%}, visc. {eta_i / ETA_TRUE - 1:+.1%}; measured-input "
                  f"fit E {e_m / E_TRUE - 1:+.1%}, visc. {eta_m / ETA_TRUE - 1:+.1%}", flush=True)
    lbf = spine.units("youngsModulus")
    poise = spine.units("viscosity")
    fig, axes = plt.subplots(1, 2, figsize=(11, 5.2))
    for rate in rates:
        sel = [r for r in rows if r["onset_g_s"] == rate]
        x = [r["level_g"] for r in sel]
        (line,) = axes[0].plot(x, [lbf.to(r["ideal"][0], "lbf/ft2") for r in sel], "-o", ms=3,
                               label=f"{rate:g} g/s, ideal-ramp input")
        axes[0].plot(x, [lbf.to(r["measured"][0], "lbf/ft2") for r in sel], "s", mfc="none",
                     color=line.get_color(), label=f"{rate:g} g/s, measured input")
    axes[0].axhline(lbf.to(E_TRUE, "lbf/ft2"), color="k", lw=0.8, label="truth")
    axes[0].set_xlabel("plateau (mean acceleration) [g]")
    axes[0].set_ylabel("fitted E [lbf/ft2]")
    axes[0].set_title("Fitted E against level and onset rate (cf. Fig. 6)", fontsize=9)
    for level in levels:
        sel = [r for r in rows if r["level_g"] == level]
        x = [r["onset_g_s"] for r in sel]
        (line,) = axes[1].plot(x, [poise.to(r["ideal"][1], "poise") for r in sel], "-o", ms=3,
                               label=f"{level:g} g, ideal-ramp input")
        axes[1].plot(x, [poise.to(r["measured"][1], "poise") for r in sel], "s", mfc="none",
                     color=line.get_color())
    axes[1].axhline(poise.to(ETA_TRUE, "poise"), color="k", lw=0.8, label="truth")
    axes[1].set_xlabel("onset rate [g/s]")
    axes[1].set_ylabel("fitted viscosity [P]")
    axes[1].set_yscale("log")
    axes[1].set_title("Fitted viscosity against onset rate (cf. Fig. 7)", fontsize=9)
    for ax in axes:
        ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
        ax.grid(alpha=0.3)
    fig.suptitle(f"Synthetic family: 1 % noise, overshoot 10 % x level/10 g (our choice); squares: "
                 f"fits with the measured input", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "family.png")
    plt.close(fig)
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv", type=Path, help="fit this file instead of the synthetic demo")
    parser.add_argument("--fmi", default="2.0", choices=("2.0", "3.0"))
    parser.add_argument("--cells", type=int, default=100)
    parser.add_argument("--quick", action="store_true", help="a smaller family, no bootstrap")
    parser.add_argument("--bootstrap", type=int, default=None,
                        help="refits for the parametric bootstrap (default 30, 0 with --quick)")
    parser.add_argument("--seeds", type=int, default=None,
                        help="noise draws for the coverage check (default 40, 0 with --quick)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bars")
    args = parser.parse_args(argv)
    if args.bootstrap is None:
        args.bootstrap = 0 if args.quick else 30
    if args.seeds is None:
        args.seeds = 0 if args.quick else 40
    plt = fig_setup()
    out = output_dir("fit")
    begin = time.perf_counter()
    with Spine(args.fmi) as spine:
        if args.csv:
            fit_csv(spine, args.csv, args, out, plt)
        else:
            demo(spine, args, out, plt)
    written = "csv_fit.json, csv_overlay.png" if args.csv else "fit.json, overlay.png, family.png"
    print(f"Wrote {out}/{{{written}}} in {time.perf_counter() - begin:.1f} s")


if __name__ == "__main__":
    main()

"""Sweeps E, viscosity, rise time and plateau on Dask, one full FMU run per point.

    .venv/bin/python examples/sweep.py [--quick] [--monte-carlo N] [--scheduler ADDRESS]
        [--workers 2] [--fmi 2.0|3.0] [--chunk 20]

By default a grid (E x viscosity x rise time x plateau) runs on a local dask.distributed cluster of
`--workers` single-threaded worker processes; `--scheduler ADDRESS` runs the same tasks on an
existing cluster instead. Each task is a chunk of points run by one worker through fmpy with one
FMU instance that it resets between runs. The FMU travels to the workers as bytes (scattered once),
and the helper module examples/spine.py by `upload_file`, so the workers need no shared files.

The whole sweep runs twice, first restricted to one worker, then on two (if the cluster has two),
and the runs per second of each and the speed-up are printed; the two runs must give identical
results (each point is deterministic). Writes results.csv, sweep_dlf.png, sweep_stress.png and
sweep.json under target/examples/sweep/.
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import logging
import os
import time
from pathlib import Path

import numpy as np

import spine as spine_module
from spine import G, PEAKS, YOUNGS_MODULUS, fig_setup, fmu_path, output_dir

HERE = Path(__file__).resolve().parent
COLUMNS = ("youngsModulus", "viscosity", "rise", "plateau") + PEAKS


def grid_points(quick: bool):
    if quick:
        es = YOUNGS_MODULUS * np.array([0.8, 1.2])
        etas = np.array([1e4, 1e5, 1e6, 1e7])
        rises = np.array([0.0, 0.03, 0.06, 0.12])
        plateaus = G * np.array([4.5, 10.0])
    else:
        es = YOUNGS_MODULUS * np.array([0.7, 1.0, 1.44])
        etas = np.logspace(4, 7, 10)
        rises = np.linspace(0.0, 0.15, 11)
        plateaus = G * np.array([4.5, 7.5, 10.5, 13.5, 16.5])
    return [tuple(map(float, p)) for p in itertools.product(es, etas, rises, plateaus)]


def monte_carlo_points(n: int, seed: int):
    rng = np.random.default_rng(seed)
    es = YOUNGS_MODULUS * np.exp(rng.uniform(np.log(0.7), np.log(1.44), n))
    etas = np.exp(rng.uniform(np.log(1e4), np.log(1e7), n))
    rises = rng.uniform(0.0, 0.15, n)
    plateaus = G * rng.uniform(3.0, 15.0, n)
    return [tuple(map(float, p)) for p in zip(es, etas, rises, plateaus)]


def run_on(client, workers, fmu, version, points, chunk, progress, label, cells=100):
    """Runs `points` in chunks on `workers`; returns (rows in point order, wall seconds, worker
    CPU seconds)."""
    from tqdm import tqdm

    chunks = [points[i : i + chunk] for i in range(0, len(points), chunk)]
    begin = time.perf_counter()
    futures = [
        client.submit(spine_module.run_batch, fmu, version, c, cells=cells, workers=workers,
                      pure=False)
        for c in chunks
    ]
    index = {f.key: k for k, f in enumerate(futures)}
    results = [None] * len(chunks)
    cpu = 0.0
    from distributed import as_completed

    with tqdm(total=len(points), desc=label, unit="run", disable=not progress, leave=False) as bar:
        for future in as_completed(futures):
            rows, seconds = future.result()
            results[index[future.key]] = rows
            cpu += seconds
            bar.update(len(rows))
    seconds = time.perf_counter() - begin
    return [row for rows in results for row in rows], seconds, cpu


def maps(points, rows, out, plt, monte_carlo):
    """sweep_dlf.png and sweep_stress.png. Units are SI throughout (E in MPa, viscosity in Pa s,
    stress in kPa), and stresses keep the FMU's sign: negative in compression."""
    data = np.array([p + r for p, r in zip(points, rows)])
    e, eta, rise, plateau = data[:, 0], data[:, 1], data[:, 2], data[:, 3]
    dlf = data[:, 4] / plateau
    stress = data[:, 6]
    es = np.unique(e)
    if monte_carlo:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        sc = axes[0].scatter(rise * 1e3, eta, c=dlf, s=6, cmap="viridis", vmin=0, vmax=2)
        axes[0].set_yscale("log")
        axes[0].set_xlabel("rise time [ms]")
        axes[0].set_ylabel("viscosity [Pa s]")
        axes[0].set_title(f"Dynamic load factor, {len(points)} Monte Carlo runs (max {dlf.max():.3f})")
        fig.colorbar(sc, ax=axes[0], label="peak head / plateau")
        sc = axes[1].scatter(rise * 1e3, plateau / G, c=stress / 1e3, s=6, cmap="magma")
        axes[1].set_xlabel("rise time [ms]")
        axes[1].set_ylabel("plateau [g]")
        axes[1].set_title("Peak compressive stress")
        fig.colorbar(sc, ax=axes[1], label="stress [kPa] (negative: compression)")
        fig.tight_layout()
        fig.savefig(out / "sweep_dlf.png")
        plt.close(fig)
        return
    etas = np.unique(eta)
    rises = np.unique(rise)
    plateaus = np.unique(plateau)
    fig, axes = plt.subplots(1, len(es), figsize=(4.8 * len(es), 4.2), squeeze=False, sharey=True)
    for ax, ev in zip(axes[0], es):
        sel = (e == ev) & (plateau == plateaus[0])
        z = np.full((len(etas), len(rises)), np.nan)
        for k in np.flatnonzero(sel):
            z[np.searchsorted(etas, eta[k]), np.searchsorted(rises, rise[k])] = dlf[k]
        mesh = ax.pcolormesh(rises * 1e3, etas, z, cmap="viridis", vmin=0.8, vmax=2.0,
                             shading="nearest")
        cs = ax.contour(rises * 1e3, etas, z, levels=[1.2, 1.5, 1.8, 1.95], colors="w",
                        linewidths=0.8)
        ax.clabel(cs, fontsize=9)
        ax.set_yscale("log")
        ax.set_xlabel("rise time [ms]")
        ax.set_title(f"DLF, E = {ev / 1e6:.3g} MPa (max {np.nanmax(z):.3f})")
    axes[0][0].set_ylabel("viscosity [Pa s]")
    fig.colorbar(mesh, ax=axes[0].tolist(), label="peak head / plateau")
    fig.savefig(out / "sweep_dlf.png", bbox_inches="tight")
    plt.close(fig)

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    ev = es[len(es) // 2]
    eta0 = etas[np.argmin(np.abs(np.log(etas / 1e5)))]
    sel = (e == ev) & (eta == eta0)
    z = np.full((len(plateaus), len(rises)), np.nan)
    for k in np.flatnonzero(sel):
        z[np.searchsorted(plateaus, plateau[k]), np.searchsorted(rises, rise[k])] = stress[k] / 1e3
    mesh = axes[0].pcolormesh(rises * 1e3, plateaus / G, z, cmap="magma", shading="nearest")
    fig.colorbar(mesh, ax=axes[0], label="peak compressive stress [kPa]\n(negative: compression)")
    axes[0].set_xlabel("rise time [ms]")
    axes[0].set_ylabel("plateau [g]")
    axes[0].set_title(f"E = {ev / 1e6:.3g} MPa, viscosity {eta0:.3g} Pa s".replace("e+0", "e"))
    sel = (e == ev) & (plateau == plateaus[0])
    z = np.full((len(etas), len(rises)), np.nan)
    for k in np.flatnonzero(sel):
        # Both negative (compression), so the ratio is positive.
        z[np.searchsorted(etas, eta[k]), np.searchsorted(rises, rise[k])] = (
            stress[k] / (-plateau[k] * 1855.4 * 0.762))
    mesh = axes[1].pcolormesh(rises * 1e3, etas, z, cmap="magma_r", shading="nearest")
    fig.colorbar(mesh, ax=axes[1],
                 label="peak compressive stress\n/ static hip stress -rho A L")
    axes[1].set_yscale("log")
    axes[1].set_xlabel("rise time [ms]")
    axes[1].set_ylabel("viscosity [Pa s]")
    axes[1].set_title("Peak compressive stress over its static value")
    fig.tight_layout()
    fig.savefig(out / "sweep_stress.png")
    plt.close(fig)


def read_results(path: Path):
    """The points and result rows of a results.csv that this script wrote."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        if header != list(COLUMNS):
            raise SystemExit(f"{path}: not a results.csv of this script (columns {header})")
        data = [[float(x) for x in row] for row in r]
    return [tuple(d[:4]) for d in data], [tuple(d[4:]) for d in data]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 64-point grid")
    parser.add_argument("--monte-carlo", type=int, metavar="N", help="N random points, not a grid")
    parser.add_argument("--seed", type=int, default=1968)
    parser.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler")
    parser.add_argument("--workers", type=int, default=2, help="local cluster size")
    parser.add_argument("--fmi", default="2.0", choices=("2.0", "3.0"))
    parser.add_argument("--chunk", type=int, default=20, help="points per Dask task")
    parser.add_argument("--cells", type=int, default=100)
    parser.add_argument("--no-progress", action="store_true")
    parser.add_argument("--redraw", type=Path, metavar="CSV",
                        help="only draw the pictures from the results.csv of an earlier run "
                             "(with --monte-carlo N if that run was one)")
    args = parser.parse_args(argv)
    if args.redraw:
        points, rows = read_results(args.redraw)
        out = output_dir("sweep")
        maps(points, rows, out, fig_setup(), bool(args.monte_carlo))
        print(f"Drew {out}/sweep_dlf.png" + ("" if args.monte_carlo else ", sweep_stress.png")
              + f" from {args.redraw}")
        return

    from distributed import Client, LocalCluster

    points = (monte_carlo_points(args.monte_carlo, args.seed) if args.monte_carlo
              else grid_points(args.quick))
    fmu = fmu_path(args.fmi).read_bytes()
    out = output_dir("sweep")
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR)
        client = Client(cluster)
    try:
        client.wait_for_workers(1)
        client.upload_file(str(HERE / "spine.py"))
        fmu_future = client.scatter(fmu, broadcast=True)
        workers = sorted(client.scheduler_info()["workers"])
        print(f"Dask: {len(workers)} workers at {client.scheduler.address}; {len(points)} points, "
              f"FMI {args.fmi}, {args.chunk} per task")
        # Warm every worker up (imports, FMU extraction, first instance) outside the timing.
        client.gather([client.submit(spine_module.run_batch, fmu_future, args.fmi, points[:1],
                                     cells=args.cells, workers=[w], pure=False) for w in workers])
        progress = not args.no_progress
        load_before = os.getloadavg()
        timings, cpu = {}, {}
        rows1, timings[1], cpu[1] = run_on(client, workers[:1], fmu_future, args.fmi, points, args.chunk,
                                   progress, "1 worker", args.cells)
        rows = rows1
        if len(workers) >= 2:
            rows2, timings[2], cpu[2] = run_on(client, workers[:2], fmu_future, args.fmi, points,
                                       args.chunk, progress, "2 workers", args.cells)
            if rows2 != rows1:
                raise SystemExit("the 2-worker sweep differs from the 1-worker sweep")
            rows = rows2
    finally:
        client.close()
        if cluster is not None:
            cluster.close()

    load = os.getloadavg()
    print(f"  load average before/after: {load_before[0]:.2f} / {load[0]:.2f} on {os.cpu_count()} "
          "cores (other work on the machine lowers the speed-up)")
    for k, secs in timings.items():
        # Worker CPU over (wall x workers): below 1 when the workers waited for a core (other
        # work on the machine) or for the scheduler.
        print(f"  {k} worker{'s' if k > 1 else ''}: {len(points)} runs in {secs:.2f} s, "
              f"{len(points) / secs:.0f} runs/s; worker CPU {1e3 * cpu[k] / len(points):.2f} ms "
              f"per run, {cpu[k] / (secs * k):.0%} of {k} core{'s' if k > 1 else ''}")
    speedup = timings[1] / timings[2] if 2 in timings else None
    if speedup:
        print(f"  speed-up from 1 to 2 workers: {speedup:.2f} (this machine has 2 shared cores)")

    with open(out / "results.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for p, r in zip(points, rows):
            w.writerow([repr(x) for x in p + tuple(r)])
    plt = fig_setup()
    maps(points, rows, out, plt, bool(args.monte_carlo))
    dlf = np.array([r[0] / p[3] for p, r in zip(points, rows)])
    summary = dict(points=len(points), fmi=args.fmi, workers=len(workers),
                   seconds={str(k): v for k, v in timings.items()},
                   runs_per_second={str(k): len(points) / v for k, v in timings.items()},
                   worker_cpu_seconds={str(k): v for k, v in cpu.items()},
                   speedup_1_to_2=speedup, dlf_max=float(dlf.max()), dlf_min=float(dlf.min()),
                   mode="monte-carlo" if args.monte_carlo else "grid", seed=args.seed,
                   cells=args.cells, load_average=[load_before[0], load[0]],
                   cpu_count=os.cpu_count())
    (out / "sweep.json").write_text(json.dumps(summary, indent=1))
    print(f"  dynamic load factor over the sweep: {dlf.min():.3f} .. {dlf.max():.3f}")
    print(f"Wrote {out}/results.csv, sweep_dlf.png" + ("" if args.monte_carlo else
          ", sweep_stress.png") + ", sweep.json")


if __name__ == "__main__":
    main()

"""Runs every benchmark of the ViscoelasticSpine FMU side by side and writes
target/bench/report.md (with target/bench/bench_*.png and results.json).

    .venv/bin/python bench/run.py [--quick] [--cap SECONDS] [--docs] [--skip-cargo]

Needs the packaged spine FMUs (`cargo xtask fmu`; run.py calls it when they are missing). It
builds and packages the no-op FMU (fmus/noop) and the PythonFMU peer itself, generates the exact
reference (examples/exact_reference), runs `cargo bench --bench rod` (core throughput) and
`cargo bench --bench fmi_host` (compiled host loop: FMI overhead, real-time factor, accuracy per
cost of the FMU), then the Python peers: the numpy method of characteristics, the same wrapped
with PythonFMU, the method of lines with scipy's BDF and LSODA (each sweep capped at --cap CPU
seconds), fmpy's view of the spine against the no-op FMU, and the Dask sweep
(examples/sweep.py) on 1 and 2 workers. Every peer is checked for the same answer as the FMU
before it is timed. --docs also writes docs/benchmarks.md and docs/img/bench_*.png.
"""

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from datetime import datetime, timezone
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import fmus  # noqa: E402
import measure  # noqa: E402
import report  # noqa: E402

ROOT = fmus.ROOT


def log(msg):
    print(f"[bench {time.strftime('%H:%M:%S')}] {msg}", flush=True)


def cargo(args, env=None, capture=False, show=True):
    """Runs cargo in the repository; with `capture`, also returns its standard output, which
    (with `show`) is shown line by line as it comes: a benchmark's table is its progress."""
    cmd = ["cargo", *args]
    log("$ " + " ".join(cmd))
    if not capture:
        subprocess.run(cmd, cwd=ROOT, env=env, check=True)
        return None
    lines = []
    with subprocess.Popen(cmd, cwd=ROOT, env=env, text=True, stdout=subprocess.PIPE) as p:
        for line in p.stdout:
            lines.append(line)
            if show:
                print(f"    {line}", end="", flush=True)
    if p.returncode:
        raise subprocess.CalledProcessError(p.returncode, cmd)
    return "".join(lines)


def parse_rod(text):
    """Rows of `cargo bench --bench rod`: N, material, portable and AVX2 ns per cell update
    (the first table; the later ones are the head mass's and the reference loops')."""
    rows = []
    for line in text.split("\n# A 5 kg head")[0].splitlines():
        m = re.match(r"\s*(\d+)\s+(Elastic|Maxwell|SLS|(?:SLS)?Cross[\d.]+)\s+([\d.]+)\s+"
                     r"([\d.]+|n/a)\s*$", line)
        if m:
            rows.append(dict(cells=int(m[1]), material=m[2], portable=float(m[3]),
                             avx2=None if m[4] == "n/a" else float(m[4])))
    if not rows:
        raise RuntimeError("no table in the output of cargo bench --bench rod:\n" + text)
    return rows


def parse_reference(text):
    """Rows of the rod bench's reference-loop table: N, material, the plain C loop's and the
    rod's AVX2 ns per cell update (medians), the paired ratio rod / C loop and the ratio of the
    medians rod / the Maxwell rod."""
    rows = []
    for line in text.splitlines():
        m = re.match(r"\s*(\d+)\s+(Maxwell|SLS)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s*$",
                     line)
        if m:
            rows.append(dict(cells=int(m[1]), material=m[2], c_loop=float(m[3]),
                             rod=float(m[4]), rod_over_c=float(m[5]),
                             over_maxwell=float(m[6])))
    return rows


def parse_ratios(text):
    """Rows of the rod bench's ratio table: N, material, and the paired ratios to the linear
    Maxwell rod on the portable and the AVX2 kernel."""
    rows = []
    for line in text.splitlines():
        m = re.match(r"\s*(\d+)\s+(Elastic|Maxwell|SLS|(?:SLS)?Cross[\d.]+)\s+([\d.]+)\s+"
                     r"([\d.]+|n/a)\s+ratio\s*$", line)
        if m:
            rows.append(dict(cells=int(m[1]), material=m[2], portable=float(m[3]),
                             avx2=None if m[4] == "n/a" else float(m[4])))
    return rows


def machine():
    def first(cmd):
        try:
            return subprocess.run(cmd, capture_output=True, text=True).stdout.strip()
        except OSError:
            return "?"
    model = "?"
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            model = line.split(":", 1)[1].strip()
            break
    import fmpy
    import numpy
    import scipy
    return dict(
        date=datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        cpu=model, cores=os.cpu_count(), kernel=platform.release(),
        os=first(["sh", "-c", ". /etc/os-release && echo $PRETTY_NAME"]),
        load=" / ".join(f"{x:.2f}" for x in os.getloadavg()),
        rustc=first(["rustc", "--version"]), python=platform.python_version(),
        numpy=numpy.__version__, scipy=scipy.__version__, fmpy=fmpy.__version__,
        commit=first(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"]),
        dirty=bool(first(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"])),
    )


class Stages:
    """Numbered progress lines: which part of the run this is and how long the run has taken."""

    def __init__(self, total):
        self.total, self.done, self.begin = total, 0, time.time()

    def next(self, what):
        self.done += 1
        minutes = (time.time() - self.begin) / 60
        log(f"({self.done}/{self.total}, {minutes:.1f} min so far) {what}")


def find_fmus():
    """The packaged spine and no-op FMUs (packaged by `cargo xtask fmu` when missing) and the
    PythonFMU peer."""
    try:
        spine = {v: fmus.spine(v) for v in ("2.0", "3.0")}
        noop = fmus.noop()
    except FileNotFoundError:
        cargo(["xtask", "fmu"])
        spine = {v: fmus.spine(v) for v in ("2.0", "3.0")}
        noop = fmus.noop()
    numpy_fmu = fmus.pythonfmu_spine()
    log(f"FMUs: {spine} {noop} {numpy_fmu}")
    return spine, noop, numpy_fmu


def run_cargo_benches(out, quick, spine, noop, numpy_fmu, stages):
    """The exact reference, `cargo bench --bench rod` and `--bench fmi_host`, into `out`."""
    quick_flag = ["--", "--quick"] if quick else []
    stages.next("the exact reference (examples/exact_reference)")
    ref = cargo(["run", "--quiet", "--release", "--example", "exact_reference"], capture=True,
                show=False)
    (out / "exact_ramp.csv").write_text(ref)
    stages.next("core throughput (cargo bench --bench rod)")
    (out / "rod.txt").write_text(cargo(["bench", "--bench", "rod", *quick_flag], capture=True))
    env = dict(os.environ,
               BENCH_SPINE_FMU2=str(spine["2.0"]), BENCH_SPINE_FMU3=str(spine["3.0"]),
               BENCH_NOOP_FMU2=str(noop["2.0"]), BENCH_NOOP_FMU3=str(noop["3.0"]))
    try:
        # The compiled host embeds this interpreter for the PythonFMU peer.
        env.update(BENCH_NUMPY_FMU2=str(numpy_fmu), BENCH_LIBPYTHON=str(fmus.libpython()),
                   PYTHONPATH=os.pathsep.join(p for p in sys.path if "site-packages" in p))
    except FileNotFoundError as e:
        log(f"no PythonFMU peer in the compiled host loop: {e}")
    host_args = ["--json", str(out / "fmi_host.json")] + (["--quick"] if quick else [])
    stages.next("compiled host loop (cargo bench --bench fmi_host)")
    cargo(["bench", "--bench", "fmi_host", "--", *host_args], env=env)
    stages.next("the Maxwell rod before the materials change (bench/before.sh)")
    if quick:
        # It builds the older tree (a minute or two): the full run only.
        log("skipped under --quick")
        (out / "before.txt").write_text("skipped under --quick\n")
        return
    before = subprocess.run(["bash", str(HERE / "before.sh")], capture_output=True, text=True,
                            stdin=subprocess.DEVNULL)
    (out / "before.txt").write_text(before.stdout + before.stderr)
    if before.returncode != 0:
        log(f"bench/before.sh failed (exit {before.returncode}), no comparison with the build "
            f"before the materials change: {before.stderr.strip()[-300:]}")


def parse_before(text):
    """bench/before.sh's result: {cells: (before, now, ratio)}, the medians in ns per cell
    update and the median of the rounds' ratios, or {}."""
    m = re.search(r"medians, ns per cell update: before ([\d.]+) / ([\d.]+), now ([\d.]+) / "
                  r"([\d.]+); now / before, the median of the rounds: ([\d.]+) \(N = 100\), "
                  r"([\d.]+) \(N = 1000\)", text)
    if not m:
        return {}
    return {"100": (float(m[1]), float(m[3]), float(m[5])),
            "1000": (float(m[2]), float(m[4]), float(m[6]))}


def extract_fmus(out, spine, noop, numpy_fmu):
    unz = out / "unzipped"
    if unz.exists():
        shutil.rmtree(unz)
    return {
        "spine FMI 2.0": measure.extract(spine["2.0"], unz),
        "no-op FMI 2.0": measure.extract(noop["2.0"], unz),
        "spine FMI 3.0": measure.extract(spine["3.0"], unz),
        "no-op FMI 3.0": measure.extract(noop["3.0"], unz),
        "PythonFMU numpy FMI 2.0": measure.extract(numpy_fmu, unz),
    }


def measure_costs(results, dirs, quick, stages):
    """Per-step costs: numpy against the FMU, and fmpy's loop and simulate_fmu against the no-op."""
    stages.next("numpy method of characteristics: CPU per internal step")
    results["numpy_step"] = {str(n): measure.numpy_step_cost(n, steps=300 if quick else 2000,
                                                             reps=3 if quick else 7)
                             for n in (10, 100, 1000)}
    r, a, b = measure.numpy_vs_fmu_step(dirs["spine FMI 2.0"], reps=7 if quick else 31)
    results["numpy_vs_fmu_step"] = dict(ratio=r, numpy_seconds=a, fmu_seconds=b)
    stages.next("fmpy: per-step cost of the spine, the no-op FMU and the PythonFMU peer")
    pairs = [(f"spine FMI {v}", f"no-op FMI {v}") for v in ("2.0", "3.0")]
    results["fmpy_loop"], results["fmpy_loop_ratio"] = measure.fmpy_overhead(
        dirs, steps=300, reps=11 if quick else 1001, numpy_steps=30, pairs=pairs)
    # A thousand repetitions (about 10 s): with a hundred, the paired ratio still moved by
    # +-0.015 between runs, with a thousand by about +-0.01.
    results["fmpy_loop_reps"] = 11 if quick else 1001
    stages.next("fmpy: simulate_fmu of the spine and the no-op FMU")
    sim = measure.fmpy_simulate_overhead(
        {k: dirs[k] for k in ("spine FMI 2.0", "no-op FMI 2.0", "spine FMI 3.0",
                              "no-op FMI 3.0")},
        short=0.1 if quick else 0.5, long=0.3 if quick else 2.0, reps=3 if quick else 21,
        pairs=pairs)
    results["fmpy_simulate"], results["fmpy_simulate_ratio"] = sim["step"], sim["step_ratio"]
    results["fmpy_simulate_call"] = sim["call"]
    results["fmpy_simulate_whole"] = sim["whole"]
    results["fmpy_simulate_whole_ratio"] = sim["whole_ratio"]
    results["fmpy_simulate_seconds"] = dict(short=0.1 if quick else 0.5,
                                            long=0.3 if quick else 2.0)
    from fmpy import read_model_description
    results["fmpy_variables"] = {k: len(read_model_description(dirs[k]).modelVariables)
                                 for k in ("spine FMI 2.0", "no-op FMI 2.0")}


def measure_accuracy(results, dirs, times, exact, quick, cap, stages):
    """Accuracy per cost: numpy, the FMU through fmpy, the method of lines (BDF, LSODA)."""
    ns = [25, 50, 100] if quick else [25, 50, 100, 200, 400, 800, 1600, 3200]
    stages.next("numpy: accuracy per cost")
    results["acc_numpy"] = measure.accuracy_numpy(times, exact, ns, reps=1 if quick else 3,
                                                  cap=cap)
    stages.next("spine FMU through fmpy: accuracy per cost")
    results["acc_fmpy"] = measure.accuracy_fmpy(dirs["spine FMI 2.0"], times, exact, ns,
                                                reps=1 if quick else 5)
    mol_ns = [25 * 2 ** k for k in range(16)]
    for method in ("BDF", "LSODA"):
        stages.next(f"method of lines, {method}: accuracy per cost (cap {cap:.0f} s CPU)")
        rows, capped = measure.accuracy_mol(times, exact, mol_ns, method, cap=cap)
        results[f"acc_mol_{method}"] = dict(rows=rows, capped=capped)
        log(f"  {rows[-1]}")


def run_sweep(results, commands, spine, quick, stages):
    stages.next("Dask sweep on 1 and 2 workers (examples/sweep.py)")
    sweep_args = [sys.executable, str(ROOT / "examples" / "sweep.py"), "--no-progress"]
    if quick:
        sweep_args.append("--quick")
    commands.append(" ".join(["python", "examples/sweep.py", *sweep_args[2:]]))
    results["sweep"] = dict(error="examples/sweep.py did not finish")
    try:
        subprocess.run(sweep_args, cwd=ROOT, check=True, env=dict(
            os.environ, VISCOELASTIC_SPINE_FMU2=str(spine["2.0"]),
            VISCOELASTIC_SPINE_FMU3=str(spine["3.0"])))
        sj = fmus.TARGET / "examples" / "sweep" / "sweep.json"
        results["sweep"] = json.loads(sj.read_text())
    except (subprocess.CalledProcessError, FileNotFoundError, json.JSONDecodeError) as e:
        results["sweep"] = dict(error=str(e))


def publish(results, out, docs):
    """results.json, the report and its pictures under `out`; with `docs`, also
    docs/benchmarks.md and docs/img/bench_*.png."""
    (out / "results.json").write_text(json.dumps(results, indent=1, default=str))
    text = report.write(results, out, img_prefix="")
    log(f"wrote {out / 'report.md'}")
    if docs:
        docs = ROOT / "docs"
        (docs / "img").mkdir(parents=True, exist_ok=True)
        for png in out.glob("bench_*.png"):
            shutil.copy(png, docs / "img" / png.name)
        (docs / "benchmarks.md").write_text(report.render(results, img_prefix="img/"))
        log(f"wrote {docs / 'benchmarks.md'} and docs/img/bench_*.png")
    print(text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="small sizes, few repetitions")
    ap.add_argument("--cap", type=float, default=None,
                    help="CPU seconds per method-of-lines sweep (default 180, quick 15); the "
                         "wall-time cap is twice that")
    ap.add_argument("--docs", action="store_true", help="also write docs/benchmarks.md")
    ap.add_argument("--skip-cargo", action="store_true",
                    help="reuse target/bench/{rod.txt,fmi_host.json,exact_ramp.csv}")
    ap.add_argument("--skip-sweep", action="store_true", help="no Dask sweep")
    ap.add_argument("--out", type=Path, default=fmus.TARGET / "bench",
                    help="where the report goes (default target/bench)")
    args = ap.parse_args(argv)
    out = args.out.resolve()
    quick = args.quick
    cap = args.cap if args.cap is not None else (15.0 if quick else 180.0)
    out.mkdir(parents=True, exist_ok=True)
    started = time.time()
    stages = Stages(total=(0 if args.skip_cargo else 4) + 8 + (0 if args.skip_sweep else 1))
    results = dict(quick=quick, cap=cap, machine_before=machine())
    commands = [f"{Path(sys.executable).name} bench/run.py " + " ".join(argv or sys.argv[1:])]

    spine, noop, numpy_fmu = find_fmus()
    if not args.skip_cargo:
        run_cargo_benches(out, quick, spine, noop, numpy_fmu, stages)
    commands += ["cargo run --release --example exact_reference > target/bench/exact_ramp.csv",
                 "cargo bench --bench rod" + (" -- --quick" if quick else ""),
                 "cargo bench --bench fmi_host -- " + " ".join(
                     ["--json", "target/bench/fmi_host.json"] + (["--quick"] if quick else []))]
    rod_txt = (out / "rod.txt").read_text()
    results["rod"] = parse_rod(rod_txt)
    results["reference_loops"] = parse_reference(rod_txt)
    results["rod_ratios"] = parse_ratios(rod_txt)
    before_txt = out / "before.txt"
    results["maxwell_before"] = parse_before(before_txt.read_text()) if before_txt.exists() else {}
    if results["maxwell_before"]:
        commands.append("bash bench/before.sh")
    results["host"] = json.loads((out / "fmi_host.json").read_text())
    times, exact = measure.load_reference(out / "exact_ramp.csv")
    results["reference_points"] = len(times)

    # Same answer first.
    dirs = extract_fmus(out, spine, noop, numpy_fmu)
    stages.next("checking that every peer gives the FMU's answer")
    results["checks"] = measure.check_same_answers(dirs["spine FMI 2.0"],
                                                   dirs["PythonFMU numpy FMI 2.0"], times, exact)
    log(f"checks: {results['checks']}")
    measure_costs(results, dirs, quick, stages)
    measure_accuracy(results, dirs, times, exact, quick, cap, stages)
    if not args.skip_sweep:
        run_sweep(results, commands, spine, quick, stages)

    results["machine"] = machine()
    results["wall_seconds"] = time.time() - started
    results["commands"] = commands
    publish(results, out, args.docs)


if __name__ == "__main__":
    main()

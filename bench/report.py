"""Writes the benchmark report (markdown and plots) from bench/run.py's results."""

import math
from pathlib import Path

LENGTH = 0.762
WAVE_SPEED = math.sqrt(1.197e6 / 1855.4)
TARGETS = (1e-4, 1e-6)


def _fmt_s(x):
    if x is None:
        return "-"
    if x >= 1:
        return f"{x:.3g} s"
    if x >= 1e-3:
        return f"{x * 1e3:.3g} ms"
    if x >= 1e-6:
        return f"{x * 1e6:.3g} us"
    return f"{x * 1e9:.3g} ns"


def _e(x):
    return "-" if x is None else f"{x:.2e}"


def _met(ok):
    return "**met**" if ok else "**not met**"


def core_step_seconds(results, cells):
    """CPU seconds per internal step of the core, from fmi_host (thread CPU time, as the numpy
    peer's) or else from the rod bench's wall-clock figure."""
    ns = results["host"].get("core_internal_step_ns", {}).get(str(cells))
    if ns is not None:
        return ns * 1e-9
    per_cell = core_ns_per_cell(results, cells)
    return None if per_cell is None else per_cell * (cells + 1) * 1e-9


def core_ns_per_cell(results, cells, material="Maxwell"):
    for r in results["rod"]:
        if r["cells"] == cells and r["material"] == material:
            return r["avx2"] if r["avx2"] is not None else r["portable"]
    return None


def paired_ratio(results, cells, material):
    """The rod bench's paired ratio of `material` to the linear Maxwell rod at N = `cells` (AVX2
    where measured), or None."""
    for r in results.get("rod_ratios", []):
        if r["cells"] == cells and r["material"] == material:
            return r["avx2"] if r["avx2"] is not None else r["portable"]
    return None


def first_reaching(rows, target):
    for r in rows:
        if r.get("max_error") is not None and r["max_error"] <= target:
            return r
    return None


def material_targets(results):
    """Issue 12's rows: each rod against its plain C loop and the standard linear solid against
    the Maxwell rod (same run), the Maxwell rod against its figure before the change."""
    out = []
    ref = results.get("reference_loops", [])
    for cells in (100, 1000):
        rows = {r["material"]: r for r in ref if r["cells"] == cells}
        for m in ("Maxwell", "SLS"):
            if m in rows:
                r = rows[m]["rod_over_c"]
                out.append((f"{m} rod no slower than its plain C loop, N = {cells}",
                            f"{rows[m]['rod']:.2f} ns vs {rows[m]['c_loop']:.2f} ns (medians): "
                            f"{r:.2f} x (median of paired samples)", _met(r <= 1.0)))
        sls, now = core_ns_per_cell(results, cells, "SLS"), core_ns_per_cell(results, cells)
        r = paired_ratio(results, cells, "SLS")
        if sls is not None and now is not None and r is not None:
            meas = (f"{sls:.2f} ns vs {now:.2f} ns (medians): {r:.2f} x (median of paired "
                    "samples, the rod bench's ratio table)")
            if "SLS" in rows:
                meas += (f"; in the reference loops' table {rows['SLS']['over_maxwell']:.2f} x (its "
                         "medians)")
            out.append((f"standard linear solid <= 1.6 x the Maxwell rod per cell update, N = "
                        f"{cells}", meas, _met(r <= 1.6)))
        before = results.get("maxwell_before", {}).get(str(cells))
        if before is not None:
            was, now, ratio = before
            out.append((f"Maxwell rod no slower than before the materials change, N = {cells}",
                        f"{now:.3f} ns vs {was:.3f} ns at commit b163696 (bench/before.sh: one "
                        f"probe built from both trees, run in alternation; medians): {ratio:.2f} x "
                        "(median of the rounds' ratios)", _met(ratio <= 1.0)))
    return out


def headline(results):
    """(target, measured, verdict) rows."""
    out = []
    oh = results["host"]["overhead_ns_per_step"]
    core = oh["core"]
    for v in ("2.0", "3.0"):
        k = f"spine FMI {v}"
        if k in oh:
            r = oh[k] / core
            out.append((f"compiled host loop (fmi crate), FMI {v}: spine per 1 ms step <= 1.5 x "
                        "core for the same simulated time, N = 100",
                        f"{oh[k]:.0f} ns vs {core:.0f} ns: {r:.2f} x", _met(r <= 1.5)))
    fl = results["fmpy_loop"]
    fs = results["fmpy_simulate"]
    for v in ("2.0", "3.0"):
        a, b = f"spine FMI {v}", f"no-op FMI {v}"
        if a in fl and b in fl:
            # The median of paired ratios (see measure.fmpy_overhead), else that of the medians.
            r1 = results.get("fmpy_loop_ratio", {}).get(f"{a} / {b}", fl[a] / fl[b])
            r2 = results.get("fmpy_simulate_ratio", {}).get(
                f"{a} / {b}", fs[a] / fs[b] if a in fs and b in fs else None)
            meas = (f"own step loop {r1:.3f} x (median of paired samples; medians "
                    f"{_fmt_s(fl[a])} vs {_fmt_s(fl[b])} per step)")
            if r2 is not None:
                meas += f"; simulate_fmu {r2:.3f} x per step (paired likewise)"
            whole = results.get("fmpy_simulate_whole_ratio", {}).get(f"{a} / {b}")
            if whole is not None:
                long = results.get("fmpy_simulate_seconds", {}).get("long")
                meas += (f"; a whole simulate_fmu call of {long:g} s: {whole:.3f} x (its "
                         "per-call costs included; see below)")
            out.append((f"fmpy, FMI {v}: spine vs no-op FMU per 1 ms step <= 1.1",
                        meas, _met(r1 <= 1.1 and (r2 is None or r2 <= 1.1))))
    ours = core_step_seconds(results, 100)
    paired = results.get("numpy_vs_fmu_step")
    if paired is not None:
        r = paired["ratio"]
        meas = (f"{_fmt_s(paired['numpy_seconds'])} vs {_fmt_s(paired['fmu_seconds'])} (the FMU, "
                f"long doStep calls): {r:.0f} x, median of paired samples in one process")
        if ours is not None:
            np100 = results["numpy_step"]["100"]
            meas += (f"; against the core's own figure: {_fmt_s(np100)} vs {_fmt_s(ours)}: "
                     f"{np100 / ours:.0f} x (measured apart)")
        out.append(("numpy method of characteristics, per internal step at N = 100: ours >= 100 x "
                    "faster", meas, _met(r >= 100)))
    elif ours is not None:
        np100 = results["numpy_step"]["100"]
        r = np100 / ours
        out.append(("numpy method of characteristics, per internal step at N = 100: ours >= 100 x "
                    "faster", f"{_fmt_s(np100)} vs {_fmt_s(ours)}: {r:.0f} x", _met(r >= 100)))
    py = oh.get("PythonFMU numpy FMI 2.0")
    if py is not None:
        r = py / oh["spine FMI 2.0"]
        rf = results["fmpy_loop"].get("PythonFMU numpy FMI 2.0")
        extra = ""
        if rf is not None:
            extra = (f"; through fmpy {rf / fl['spine FMI 2.0']:.1f} x (fmpy's own per-step cost "
                     "narrows it)")
        out.append(("PythonFMU-wrapped numpy, compiled host loop, per 1 ms step: >= 100 x slower",
                    f"{_fmt_s(py * 1e-9)} vs {_fmt_s(oh['spine FMI 2.0'] * 1e-9)}: {r:.0f} x"
                    + extra, _met(r >= 100)))
    ours_rows = results["host"]["accuracy"]
    for method in ("BDF", "LSODA"):
        mol = results.get(f"acc_mol_{method}")
        if mol is None:
            continue
        for target in TARGETS:
            o = first_reaching(ours_rows, target)
            m = first_reaching(mol["rows"], target)
            name = (f"method of lines + {method}: CPU to reach {target:.0e} of the plateau >= 100 x "
                    "ours")
            if o is None:
                out.append((name, "ours did not reach it in the N range measured", "**not met**"))
                continue
            of = first_reaching(results.get("acc_fmpy", []), target)
            via = (f" (through fmpy: N = {of['cells']}, {_fmt_s(of['cpu_seconds'])})"
                   if of else "")
            if m is not None:
                r = m["cpu_seconds"] / o["cpu_seconds"]
                out.append((name, f"{method} N = {m['cells']}: {_fmt_s(m['cpu_seconds'])}; ours "
                            f"N = {o['cells']}: {_fmt_s(o['cpu_seconds'])}: {r:.0f} x{via}",
                            _met(r >= 100)))
            else:
                spent = sum(x["cpu_seconds"] for x in mol["rows"])
                # A run that reaches the target needs a larger N than every run tried, so it
                # costs more than the largest of them (cost grows with N).
                largest = max(x["cpu_seconds"] for x in mol["rows"])
                best = min((x for x in mol["rows"] if x.get("max_error") is not None),
                           key=lambda x: x["max_error"], default=None)
                bt = (f"; its best: {_e(best['max_error'])} at N = {best['cells']}"
                      if best else "")
                r = largest / o["cpu_seconds"]
                out.append((name, f"not reached within the cap (N up to "
                            f"{mol['rows'][-1]['cells']}, {_fmt_s(spent)} CPU in all, the largest "
                            f"run {_fmt_s(largest)}{bt}); ours N = {o['cells']}: "
                            f"{_fmt_s(o['cpu_seconds'])}: > {r:.0f} x{via}",
                            _met(r >= 100) + " (lower bound)"))
    out += material_targets(results)
    for cells in (100, 1000):
        base = core_ns_per_cell(results, cells)
        for law, target in (("Cross0.5", 3), ("Cross0.8", 10), ("SLSCross0.5", 3),
                            ("SLSCross0.8", 10)):
            ns, r = core_ns_per_cell(results, cells, law), paired_ratio(results, cells, law)
            if base is None or ns is None or r is None:
                continue
            what = "the Maxwell rod" if law.startswith("Cross") else "the standard linear solid"
            out.append((f"rate-dependent dashpot in {what}, exponent {law[-3:]}: per cell update "
                        f"<= {target} x the linear Maxwell rod, N = {cells}",
                        f"{ns:.2f} ns vs {base:.2f} ns (medians): {r:.2f} x (median of paired "
                        "samples)", _met(r <= target)))
    return out


def plots(results, out_dir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    fig, ax = plt.subplots(figsize=(10.5, 5.5))
    # Where each series writes its N labels, so that series whose points meet (the FMU through
    # the compiled loop and through fmpy, at large N) do not write over each other; the two
    # method-of-lines series cross, so they label their first and last N only, beside the ends.
    left_below = dict(xytext=(-5, -4), ha="right", va="top")
    right_above = dict(xytext=(5, 3), ha="left", va="bottom")
    series = [("ours: spine FMU, compiled host loop", results["host"]["accuracy"], "o-", "C0",
               left_below),
              ("ours: spine FMU through fmpy", results.get("acc_fmpy", []), "o:", "C4",
               right_above),
              ("numpy method of characteristics", results["acc_numpy"], "s--", "C1",
               right_above)]
    for method, color in (("BDF", "C2"), ("LSODA", "C3")):
        mol = results.get(f"acc_mol_{method}")
        if mol:
            series.append((f"method of lines + scipy {method}", mol["rows"], "^-", color, None))
    for label, rows, style, color, place in series:
        rows = [r for r in rows if r.get("max_error") is not None]
        if not rows:
            continue
        xs = [r["cpu_seconds"] for r in rows]
        ys = [r["max_error"] for r in rows]
        ax.loglog(xs, ys, style, color=color, label=label)
        if place is None:
            ends = (dict(xytext=(-6, 0), ha="right", va="center"),
                    dict(xytext=(6, 0), ha="left", va="center"))
            labelled = [(rows[0], ends[0]), (rows[-1], ends[1])]
        else:
            labelled = [(r, place) for r in rows]
        for r, where in labelled:
            ax.annotate(str(r["cells"]), (r["cpu_seconds"], r["max_error"]), fontsize=9,
                        textcoords="offset points", color=color, **where)
    for t in TARGETS:
        ax.axhline(t, color="grey", lw=0.8, ls=":")
        ax.text(0.995, t, f"target {t:.0e} ", va="bottom", ha="right", fontsize=9, color="grey",
                transform=ax.get_yaxis_transform())
    ax.set_xlabel("CPU time of one 0.3 s run [s]", fontsize=11)
    ax.set_ylabel("max |head acceleration error| / plateau", fontsize=11)
    ax.set_title("Maxwell spine, 4.5 g ramp (rise 0.05 s): error against CPU time\n"
                 "(labels: number of cells N)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=9, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(out_dir / "bench_error_vs_cpu.png", dpi=110)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    for kernel, style in (("portable", "o-"), ("avx2", "s-")):
        for material, color in (("Maxwell", "C0"), ("Elastic", "C1")):
            rows = [r for r in results["rod"] if r["material"] == material and r[kernel]]
            if rows:
                a1.semilogx([r["cells"] for r in rows], [r[kernel] for r in rows], style,
                            color=color, label=f"{material}, {kernel}")
    steps = results["host"].get("core_internal_step_ns", {})
    if steps:
        a1.semilogx([int(n) for n in steps], [v / (int(n) + 1) for n, v in steps.items()], "kd",
                    label="Maxwell, run-time kernel, CPU time (fmi_host)")
    a1.set_xlabel("cells N")
    a1.set_ylabel("ns per cell update (wall clock unless noted)")
    a1.set_title("Core throughput")
    a1.grid(True, which="both", alpha=0.3)
    a1.legend(fontsize=8)
    rows = [r for r in results["rod"] if r["material"] == "Maxwell"]
    cost = [cost_per_sim_second(r) for r in rows]
    a2.loglog([r["cells"] for r in rows], cost, "o-", label="core, Maxwell (rod bench)")
    if steps:
        a2.loglog([int(n) for n in steps],
                  [v * 1e-9 * int(n) * WAVE_SPEED / LENGTH for n, v in steps.items()], "kd",
                  label="core, CPU time (fmi_host)")
    rt = results["host"]["real_time"]
    a2.loglog([r["cells"] for r in rt], [r["cpu_seconds"] / r["sim_seconds"] for r in rt], "s--",
              label="spine FMU, 1 ms steps (fmi crate)")
    a2.axhline(1.0, color="grey", lw=0.8, ls=":")
    a2.set_xlabel("cells N")
    a2.set_ylabel("CPU s per simulated s")
    a2.set_title("Cost per simulated second (grows as N^2)")
    a2.grid(True, which="both", alpha=0.3)
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir / "bench_throughput.png", dpi=110)
    plt.close(fig)


def cost_per_sim_second(row):
    ns = row["avx2"] if row["avx2"] is not None else row["portable"]
    n = row["cells"]
    steps_per_second = n * WAVE_SPEED / LENGTH
    return ns * 1e-9 * (n + 1) * steps_per_second


def _preamble(L, results, img_prefix):
    """The title, where the page comes from, the machine and the commands."""
    m = results["machine"]
    q = " (quick run: small sizes, few repetitions)" if results["quick"] else ""
    L.append("# Benchmarks" + q)
    L.append("")
    if img_prefix:
        L.append("This page is written by `bench/run.py --docs` (a copy of `target/bench/report.md`"
                 ", which `cargo xtask bench` regenerates); its figures are those of the run "
                 "below.")
        L.append("")
    L.append(f"Measured {m['date']} on {m['cpu']} ({m['cores']} cores, shared with other work: "
             f"load average {results['machine_before']['load']} before, {m['load']} after), "
             f"{m['os']}, Linux {m['kernel']}, {m['rustc']}, Python {m['python']}, numpy "
             f"{m['numpy']}, scipy {m['scipy']}, fmpy {m['fmpy']}; commit {m['commit']}"
             + (" with local changes" if m["dirty"] else "") + ".")
    L.append("")
    L.append("Every figure is a median over repetitions; each ratio comes from the same run, the "
             "variants interleaved or sampled next to each other. Costs are CPU time of the "
             "measuring thread or process, except the core throughput's wall-clock figures (its "
             "section); absolute figures vary by some 10 % between runs here, and more within a "
             "run (the machine's drift, below); ratios less.")
    L.append("")
    L.append("Produced by `bench/run.py` (what `cargo xtask bench` runs), which ran:")
    L.append("")
    L.append("```")
    L.extend(results["commands"])
    L.append("```")
    L.append("")


def _targets(L, results, img_prefix):
    """## Targets: each target, its measured value and the verdict."""
    L.append("## Targets")
    L.append("")
    L.append("| target | measured | verdict |")
    L.append("| --- | --- | --- |")
    for t, meas, verdict in headline(results):
        L.append(f"| {t} | {meas} | {verdict} |")
    L.append("")


def _core_throughput(L, results, img_prefix):
    """## Core throughput: `cargo bench --bench rod`, the reference loops, the CPU-time figures."""
    L.append("## Core throughput (`cargo bench --bench rod`)")
    L.append("")
    L.append("One cell update is one node advanced by one internal step `dt = dx/c`, with both "
             "characteristic pairs, the compression and the peaks. The cost of a simulated second "
             "is `ns x (N + 1) x N c / L`: it grows as N^2 since `dt` shrinks with `dx`. This "
             "bench times wall-clock time. On this shared machine the speed of a process drifts "
             "by up to 1.6 times for stretches of a fraction of a second to seconds, so the bench "
             "prepares every case of a table first and then samples them in rounds, each compared "
             "case right next to the case it is compared with: a figure is the median of a case's "
             "samples, a ratio the median of those adjacent samples' ratios (the method in "
             "`benches/rod.rs`). The CPU-time figures of the core below (`fmi_host`) are "
             "another measure.")
    L.append("")
    L.append("| N | material | portable ns/cell | AVX2 ns/cell | / Maxwell rod (AVX2, paired) | "
             "CPU per simulated s |")
    L.append("| ---: | --- | ---: | ---: | ---: | ---: |")
    for r in results["rod"]:
        avx2 = "-" if r["avx2"] is None else f"{r['avx2']:.3f}"
        ratio = paired_ratio(results, r["cells"], r["material"])
        ratio = "-" if ratio is None else f"{ratio:.2f}"
        L.append(f"| {r['cells']} | {r['material']} | {r['portable']:.3f} | {avx2} | {ratio} | "
                 f"{_fmt_s(cost_per_sim_second(r))} |")
    ref = results.get("reference_loops", [])
    if ref:
        L.append("")
        L.append("Against a plain C loop of each scheme (`benches/reference/loops.c`, gcc -O3 "
                 "-mavx2 -ffp-contract=off, the same work per node: both pairs, the closures, "
                 "the stress extremes and the strain), and the standard linear solid against the "
                 "Maxwell rod, in the same run (rod / C: the median of paired samples; / Maxwell rod: "
                 "of the medians):")
        L.append("")
        L.append("| N | material | C loop ns/cell | rod AVX2 ns/cell | rod / C | / Maxwell rod |")
        L.append("| ---: | --- | ---: | ---: | ---: | ---: |")
        for r in ref:
            L.append(f"| {r['cells']} | {r['material']} | {r['c_loop']:.3f} | {r['rod']:.3f} | "
                     f"{r['rod_over_c']:.2f} | {r['over_maxwell']:.2f} |")
    steps = results["host"].get("core_internal_step_ns", {})
    if steps:
        L.append("")
        L.append("The core alone in thread CPU time (`fmi_host`, Maxwell, the kernel chosen at run "
                 "time):")
        L.append("")
        L.append("| N | CPU per internal step | per cell update |")
        L.append("| ---: | ---: | ---: |")
        for n, ns in steps.items():
            L.append(f"| {n} | {_fmt_s(ns * 1e-9)} | {ns / (int(n) + 1):.3f} ns |")
    L.append("")
    L.append(f"![throughput]({img_prefix}bench_throughput.png)")
    L.append("")


def _fmi_overhead(L, results, img_prefix):
    """## FMI overhead: the compiled host loop and fmpy against the bare core and the no-op FMU."""
    host = results["host"]
    L.append("## FMI overhead at N = 100, 1 ms communication step")
    L.append("")
    L.append("Compiled host loop (`cargo bench --bench fmi_host`: the `fmi` crate loads the "
             "packaged FMUs; per step `fmi2SetReal` of the held ramp, `fmi2DoStep`, `fmi2GetReal` "
             "of the head; FMI 3.0 the same through the crate's instance). The core row calls "
             "`Rod::set_input`, `Rod::advance`, `Rod::outputs` directly for the same simulated "
             "time. The no-op FMU (fmus/noop) is built through the same FMI layer with the same "
             "input, output and capabilities; its step does nothing.")
    L.append("")
    L.append("| variant | CPU per step | x core |")
    L.append("| --- | ---: | ---: |")
    core = host["overhead_ns_per_step"]["core"]
    for k, v in host["overhead_ns_per_step"].items():
        L.append(f"| {k} | {_fmt_s(v * 1e-9)} | {v / core:.3f} |")
    L.append("")
    L.append("Through fmpy (Python): an own step loop on fmpy's `FMU2Slave`/`FMU3Slave` (set "
             "input, `doStep`, get head), and `fmpy.simulate_fmu` on the unzipped FMU with an "
             "input table of the ramp and one recorded output (fmpy sends input derivatives to "
             "both FMI 2.0 FMUs, which declare them alike).")
    L.append("")
    call = results.get("fmpy_simulate_call", {})
    L.append("| variant | own loop, per step | simulate_fmu, per step | simulate_fmu, per call |")
    L.append("| --- | ---: | ---: | ---: |")
    for k, v in results["fmpy_loop"].items():
        L.append(f"| {k} | {_fmt_s(v)} | {_fmt_s(results['fmpy_simulate'].get(k))} | "
                 f"{_fmt_s(call.get(k))} |")
    paired = results.get("fmpy_loop_ratio", {})
    if paired:
        L.append("")
        reps = results.get("fmpy_loop_reps")
        L.append("Own loop, spine over no-op, as the median of the ratios of paired samples (each "
                 "repetition runs 300 steps of every FMU in turn, so both see the same state of "
                 "a shared machine"
                 + (f"; {reps} repetitions" if reps else "") + "): "
                 + "; ".join(f"{k}: {v:.3f}" for k, v in paired.items()) + ".")
    paired_sim = results.get("fmpy_simulate_ratio", {})
    secs = results.get("fmpy_simulate_seconds", {})
    if paired_sim and secs:
        L.append("")
        L.append(f"simulate_fmu, spine over no-op, likewise: each repetition runs every FMU in "
                 f"turn for {secs['short']:g} s and for {secs['long']:g} s; the cost per step is "
                 f"the difference over the {round((secs['long'] - secs['short']) * 1000)} steps "
                 "between them, so that what simulate_fmu does once per call cancels: "
                 + "; ".join(f"{k}: {v:.3f}" for k, v in paired_sim.items()) + ".")
        whole = results.get("fmpy_simulate_whole_ratio", {})
        if whole:
            L.append("")
            L.append(f"A whole call of {secs['long']:g} s, per-call costs included: "
                     + "; ".join(f"{k}: {v:.3f}" for k, v in whole.items()) + ". The spine's "
                     "per-call cost exceeds the no-op FMU's mostly because fmpy reads and "
                     "validates the model description (the schema check and one Python object "
                     "per variable) at every call")
            nv = results.get("fmpy_variables", {})
            if "spine FMI 2.0" in nv and "no-op FMI 2.0" in nv:
                L[-1] += (f": the spine declares {nv['spine FMI 2.0']} variables in FMI 2.0 (the "
                          "11 stress stations one by one) against the no-op FMU's "
                          f"{nv['no-op FMI 2.0']}")
            L[-1] += (". So the shorter the simulation, the more a whole call's ratio shows "
                      "that rather than the step.")
    oh = host["overhead_ns_per_step"]
    fl = results["fmpy_loop"]
    if "no-op FMI 2.0" in oh and "no-op FMI 2.0" in fl:
        model = (oh["spine FMI 2.0"] - oh["no-op FMI 2.0"]) * 1e-9
        L.append("")
        L.append(f"What bounds the fmpy ratio: the spine's own work per 1 ms step at N = 100 (its "
                 f"compiled-host cost less the no-op FMU's) is {_fmt_s(model)}, and fmpy's own "
                 f"loop costs {_fmt_s(fl['no-op FMI 2.0'])} per step (the no-op FMU through it), "
                 f"so the ratio is about 1 + {_fmt_s(model)} / {_fmt_s(fl['no-op FMI 2.0'])} = "
                 f"{1 + model / fl['no-op FMI 2.0']:.2f}; 1.1 needs a host loop of at least "
                 f"{_fmt_s(10 * model)} per step (simulate_fmu's costs "
                 f"{_fmt_s(results['fmpy_simulate'].get('no-op FMI 2.0'))}). The model's "
                 "work is the 3.3 internal steps of 101 nodes that a millisecond holds, not FMI "
                 "overhead (the no-op FMU's whole step costs "
                 f"{_fmt_s(oh['no-op FMI 2.0'] * 1e-9)} in the compiled host).")
    L.append("")


def _peers(L, results, img_prefix):
    """## Peers: the same answer first, then the cost of the numpy and PythonFMU peers."""
    L.append("## Peers")
    L.append("")
    c = results["checks"]
    L.append("Same answer first (fractions of the plateau, N = 100, 300 communication steps of "
             "3 internal steps with the ramp held, unless noted):")
    L.append("")
    L.append(f"- numpy method of characteristics against the spine FMU (fmpy): "
             f"{_e(c['numpy_vs_fmu_held'])} (the held ramp's first value is a jump from rest, "
             "whose front the FMU carries analytically, docs/jumps.md, and the peer does not); "
             f"with the exact ramp at t = j tau/25: {_e(c['numpy_vs_fmu_exact_ramp'])} (the "
             "same scheme, the same IEEE operations).")
    if "pythonfmu_vs_fmu_held" in c:
        L.append(f"- the PythonFMU-wrapped numpy against the spine FMU: "
                 f"{_e(c['pythonfmu_vs_fmu_held'])}.")
    L.append(f"- method of lines (BDF, N = 200, rtol 1e-8) against the spine FMU: max "
             f"{_e(c['mol_bdf_vs_fmu_max'])}, rms {_e(c['mol_bdf_vs_fmu_rms'])}: a different "
             f"discretisation, which agrees within its own error ({_e(c['mol_bdf_error_max'])} "
             f"against the exact solution; the FMU's at N = 100: "
             f"{_e(c['fmu_error_exact_ramp'])}).")
    L.append("")
    L.append("numpy method of characteristics, CPU per internal step (both pairs and the peaks, "
             "vectorised over the nodes) against the core's (Maxwell, its kernel chosen at run "
             "time; both in CPU time, the core's from `fmi_host`):")
    L.append("")
    L.append("| N | numpy | ours | ratio |")
    L.append("| ---: | ---: | ---: | ---: |")
    for n, v in results["numpy_step"].items():
        ours = core_step_seconds(results, int(n))
        if ours is None:
            L.append(f"| {n} | {_fmt_s(v)} | - | - |")
        else:
            L.append(f"| {n} | {_fmt_s(v)} | {_fmt_s(ours)} | {v / ours:.0f} |")
    L.append("")


def _accuracy_per_cost(L, results, img_prefix):
    """## Accuracy per cost: the FMU, numpy and the method of lines."""
    host = results["host"]
    L.append("## Accuracy per cost")
    L.append("")
    L.append(f"Head acceleration on the paper's 4.5 g ramp (rise 0.05 s, paper constants) at "
             f"t_j = j tau/25 <= 0.3 s ({results['reference_points']} points, tau = L/c; grid "
             "times of every N divisible by 25) against the exact solution "
             "(`examples/exact_reference`, the reflection expansion of `tests/common/exact.rs`). "
             "The FMU gets the ramp exactly (FMI 2.0 input derivatives, its corner on a "
             "communication point), from the compiled host and from fmpy; its CPU counts from "
             "`fmi2Instantiate` to the last step (not "
             "unpacking the archive and loading the library, which a sweep does once). The method of lines restarts at the ramp's corner and gets "
             "the exact constant Jacobian (sparse for BDF, dense for LSODA), rtol 1e-10, per-"
             f"component atol scaled likewise; each solver's sweep doubles N from 25 and stops at "
             f"{results['cap']:.0f} s CPU (or twice that in wall time).")
    L.append("")
    L.append(f"![error vs CPU]({img_prefix}bench_error_vs_cpu.png)")
    L.append("")
    L.append("| solver | N | max error | rms error | CPU per run |")
    L.append("| --- | ---: | ---: | ---: | ---: |")
    for r in host["accuracy"]:
        L.append(f"| ours (FMU, fmi crate) | {r['cells']} | {_e(r['max_error'])} | "
                 f"{_e(r['rms_error'])} | {_fmt_s(r['cpu_seconds'])} |")
    for r in results.get("acc_fmpy", []):
        L.append(f"| ours (FMU, fmpy) | {r['cells']} | {_e(r['max_error'])} | "
                 f"{_e(r['rms_error'])} | {_fmt_s(r['cpu_seconds'])} |")
    for r in results["acc_numpy"]:
        L.append(f"| numpy MOC | {r['cells']} | {_e(r['max_error'])} | {_e(r['rms_error'])} | "
                 f"{_fmt_s(r['cpu_seconds'])} |")
    for method in ("BDF", "LSODA"):
        mol = results.get(f"acc_mol_{method}")
        if not mol:
            continue
        for r in mol["rows"]:
            if r.get("timed_out"):
                L.append(f"| MOL + {method} | {r['cells']} | stopped by the cap | - | > "
                         f"{_fmt_s(r['cpu_seconds'])} |")
            else:
                L.append(f"| MOL + {method} | {r['cells']} | {_e(r['max_error'])} | "
                         f"{_e(r['rms_error'])} | {_fmt_s(r['cpu_seconds'])} |")
    L.append("")
    L.append("Why the method of lines stalls: the ramp's corners travel along the rod as kinks "
             "(attenuated by the dashpot, not smoothed). The characteristics carry them exactly; a "
             "semi-discrete central scheme disperses them, and its largest error, next to each "
             "front, falls only like N^(-2/3) instead of N^(-2). The rms error falls faster. "
             "LSODA's error grows again beyond N = 400: its stress tolerance is relative to "
             "rho A L, while the head acceleration comes from the stress of the last element "
             "divided by its length; a tolerance scaled to that element makes LSODA about 100 "
             "times slower (80 s at N = 400) for the same error up to N = 400.")
    L.append("")
    rows_1ms = [r for r in host["accuracy"] if r.get("max_error_1ms") is not None]
    if rows_1ms:
        L.append("Between grid times the FMU interpolates its head acceleration in time, "
                 "corrected for the input corners that reach the head inside the grid interval "
                 "(src/rod). Its largest error at the 1 ms communication points t = k ms (the "
                 "same runs with communication points there, off the grid for most N): "
                 + ", ".join(f"N = {r['cells']}: {_e(r['max_error_1ms'])}" for r in rows_1ms)
                 + ". The peers' answers are compared with the FMU's on the grid (communication "
                 "steps of 3 internal steps), where that correction does not apply.")
    L.append("")


def _real_time(L, results, img_prefix):
    """## Real time: CPU per simulated second per grid size."""
    host = results["host"]
    L.append("## Real time (spine FMU, FMI 2.0, compiled host loop, 1 ms steps)")
    L.append("")
    L.append("| N | simulated | CPU | real-time factor |")
    L.append("| ---: | ---: | ---: | ---: |")
    for r in host["real_time"]:
        L.append(f"| {r['cells']} | {r['sim_seconds']:.3g} s | {_fmt_s(r['cpu_seconds'])} | "
                 f"{r['sim_seconds'] / r['cpu_seconds']:.3g} |")
    L.append("")


def _scale(L, results, img_prefix):
    """## Scale: the Dask sweep."""
    L.append("## Scale (Dask sweep, `examples/sweep.py`)")
    L.append("")
    s = results.get("sweep")
    if not s:
        L.append("Not run.")
    elif "error" in s:
        L.append(f"Failed: {s['error']}")
    else:
        rps = s.get("runs_per_second", {})
        L.append(f"{s.get('points')} full FMU runs (FMI {s.get('fmi')}, N = {s.get('cells')}) "
                 f"on a local dask.distributed cluster of single-threaded worker processes:")
        L.append("")
        L.append("| workers | runs per second |")
        L.append("| ---: | ---: |")
        for k, v in rps.items():
            L.append(f"| {k} | {v:.0f} |")
        if s.get("speedup_1_to_2"):
            L.append("")
            L.append(f"Speed-up from 1 to 2 workers: {s['speedup_1_to_2']:.2f} (2 cores shared "
                     f"with other work; load average {s.get('load_average')}).")
    L.append("")
    L.append(f"Whole benchmark run: {results['wall_seconds'] / 60:.1f} min wall time.")
    L.append("")


def render(results, img_prefix=""):
    """The report as Markdown; `img_prefix` is the path of its pictures from the page."""
    L = []
    for section in (_preamble, _targets, _core_throughput, _fmi_overhead, _peers,
                    _accuracy_per_cost, _real_time, _scale):
        section(L, results, img_prefix)
    return "\n".join(L)


def write(results, out_dir, img_prefix=""):
    out_dir = Path(out_dir)
    plots(results, out_dir)
    text = render(results, img_prefix)
    (out_dir / "report.md").write_text(text)
    return text

//! `cargo xtask test` and `cargo xtask demo`.

use std::process::Command;

use crate::fmu::{self, Fmus};
use crate::shell::{
    ensure_cargo_fuzz, ensure_cargo_zigbuild, ensure_debian_packages, ensure_venv, output, run,
    Ctx, Timings,
};

/// libclang for the `fmi` crate's bindgen (host tests only; the FMUs never need it) and valgrind
/// for the memory checks.
const DEBIAN_PACKAGES: &[&str] = &["libclang-dev", "valgrind"];

/// Tells the host tests where the packaged FMUs are, and that missing ones are a failure; tools
/// they start find the venv's Python, and plots never look for a display.
fn with_fmus<'a>(cmd: &'a mut Command, ctx: &Ctx, fmus: &Fmus) -> &'a mut Command {
    cmd.env("VISCOELASTIC_SPINE_FMU2", &fmus.fmi2)
        .env("VISCOELASTIC_SPINE_FMU3", &fmus.fmi3)
        .env("VISCOELASTIC_SPINE_REQUIRE_FMUS", "1")
        .env("PATH", ctx.path_with_venv())
        .env("MPLBACKEND", "Agg")
}

pub fn test(ctx: &Ctx) -> Result<(), String> {
    let mut timings = Timings::default();
    let result = test_steps(ctx, &mut timings);
    timings.print();
    result
}

fn test_steps(ctx: &Ctx, timings: &mut Timings) -> Result<(), String> {
    timings.step(
        "prerequisites (Debian packages, Python venv, cargo-zigbuild)",
        || {
            ensure_debian_packages(DEBIAN_PACKAGES)?;
            ensure_venv(ctx)?;
            ensure_cargo_zigbuild(ctx)
        },
    )?;
    timings.step("cargo fmt --all --check", || {
        run(&mut ctx.cargo(["fmt", "--all", "--check"]))
    })?;
    timings.step(
        "cargo clippy --workspace --all-targets -- -D warnings",
        || {
            run(&mut ctx.cargo([
                "clippy",
                "--workspace",
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
        },
    )?;
    let fmus = timings.step("build the FMUs (cargo xtask fmu)", || fmu::build(ctx))?;
    timings.step("cargo test --workspace --no-fail-fast", || {
        run(with_fmus(
            // Every test binary runs, so one failure does not hide the others; the step still fails.
            &mut ctx.cargo(["test", "--workspace", "--no-fail-fast"]),
            ctx,
            &fmus,
        ))
    })?;
    timings.step(
        "the random call-sequence driver under valgrind memcheck",
        || sequences_under_valgrind(ctx),
    )?;
    timings.step(
        "fuzz the FMU-state deserializer (cargo fuzz, bounded)",
        || fuzz_deserializer(ctx),
    )?;
    timings.step("cargo doc --no-deps --workspace (warnings denied)", || {
        run(ctx
            .cargo(["doc", "--no-deps", "--workspace"])
            .env("RUSTDOCFLAGS", "-D warnings"))
    })?;
    timings.step("pytest tests/python", || {
        run(with_fmus(
            Command::new(ctx.venv_python())
                .args(["-m", "pytest", "-ra", "tests/python"])
                .current_dir(&ctx.root),
            ctx,
            &fmus,
        ))
    })?;
    println!();
    println!("all checks passed");
    Ok(())
}

/// The test binary that drives thousands of random call sequences through both C ABIs, run
/// again under memcheck: no invalid access, no uninitialised value, no leak.
fn sequences_under_valgrind(ctx: &Ctx) -> Result<(), String> {
    let json = output(&mut ctx.cargo([
        "test",
        "--test",
        "fmi_abi_sequences",
        "--no-run",
        "--message-format=json",
    ]))
    .ok_or("building tests/fmi_abi_sequences.rs failed")?;
    let exe = json
        .lines()
        .filter(|l| l.contains("fmi_abi_sequences"))
        .find_map(|l| l.split("\"executable\":\"").nth(1))
        .and_then(|rest| rest.split('"').next())
        .ok_or("no executable for tests/fmi_abi_sequences.rs in cargo's output")?;
    run(Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite,indirect",
            "--error-exitcode=99",
            "-q",
        ])
        .arg(exe)
        .current_dir(&ctx.root))
}

/// A bounded run of the FMU-state deserializer's fuzz target.
fn fuzz_deserializer(ctx: &Ctx) -> Result<(), String> {
    ensure_cargo_fuzz(ctx)?;
    // Stable Rust has no sanitizers here (`-s none`); new inputs go to the ignored corpus,
    // the committed seeds are only read.
    let shell = ctx.root.join("crates").join("fmu-shell");
    let corpus = shell.join("fuzz").join("corpus").join("deserialize");
    std::fs::create_dir_all(&corpus).map_err(|e| format!("creating {}: {e}", corpus.display()))?;
    run(ctx
        .cargo(["fuzz", "run", "-s", "none", "deserialize"])
        .arg(&corpus)
        .arg(shell.join("fuzz").join("seeds"))
        .args(["--", "-runs=200000", "-max_total_time=120"])
        .current_dir(&shell))
}

pub fn demo(ctx: &Ctx) -> Result<(), String> {
    let mut timings = Timings::default();
    let fmus = timings.step("build the FMUs (cargo xtask fmu)", || fmu::build(ctx))?;
    let out = ctx.target.join("demo");
    timings.step("the paper's 4.5 g ramp through both FMUs (fmpy)", || {
        run(Command::new(ctx.venv_python())
            .arg(ctx.root.join("xtask").join("demo.py"))
            .arg("--fmu2")
            .arg(&fmus.fmi2)
            .arg("--fmu3")
            .arg(&fmus.fmi3)
            .arg("--out")
            .arg(&out)
            .env("MPLBACKEND", "Agg")
            .current_dir(&ctx.root))
    })?;
    timings.print();
    Ok(())
}

pub fn bench(ctx: &Ctx, args: &[String]) -> Result<(), String> {
    let mut timings = Timings::default();
    let fmus = timings.step("build the FMUs (cargo xtask fmu)", || fmu::build(ctx))?;
    let script = ctx.root.join("bench").join("run.py");
    if !script.is_file() {
        return Err(format!("{} does not exist", script.display()));
    }
    timings.step("benchmarks (bench/run.py)", || {
        run(with_fmus(
            Command::new(ctx.venv_python())
                .arg(&script)
                .args(args)
                .env("MPLBACKEND", "Agg")
                // Progress lines as they are printed, also when the output goes to a pipe.
                .env("PYTHONUNBUFFERED", "1")
                .current_dir(&ctx.root),
            ctx,
            &fmus,
        ))
    })?;
    timings.print();
    Ok(())
}

/// The examples `cargo xtask example NAME` knows, and the script each runs.
const EXAMPLES: &[(&str, &str)] = &[
    ("paper", "examples/paper.py"),
    ("fit", "examples/fit.py"),
    ("sweep", "examples/sweep.py"),
    ("ejection", "examples/ejection/run.py"),
    ("materials", "examples/materials.py"),
    ("rate", "examples/rate.py"),
];

pub fn example(ctx: &Ctx, args: &[String]) -> Result<(), String> {
    let names: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
    let usage = format!("usage: cargo xtask example <{}> [ARGS]", names.join(" | "));
    let (name, rest) = args.split_first().ok_or_else(|| usage.clone())?;
    let script = EXAMPLES
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, s)| ctx.root.join(s))
        .ok_or_else(|| format!("unknown example `{name}`\n{usage}"))?;
    let mut timings = Timings::default();
    let fmus = timings.step("build the FMUs (cargo xtask fmu)", || fmu::build(ctx))?;
    timings.step(&format!("example {name}"), || {
        let mut cmd = Command::new(ctx.venv_python());
        cmd.arg(&script);
        if name == "ejection" {
            // The seat, spine and injury-criteria FMUs that `xtask fmu` packaged, rather than its
            // own build.
            cmd.arg("--fmu-dir").arg(ctx.target.join("fmu"));
        }
        run(with_fmus(
            cmd.args(rest)
                .env("MPLBACKEND", "Agg")
                // Progress lines as they are printed, also when the output goes to a pipe.
                .env("PYTHONUNBUFFERED", "1")
                .current_dir(&ctx.root),
            ctx,
            &fmus,
        ))
    })?;
    timings.print();
    Ok(())
}

//! Project tasks, run as `cargo xtask <task>` (an alias in `.cargo/config.toml`):
//!
//! - `fmu`: build the library for glibc 2.17 and write `target/fmu/2.0/ViscoelasticSpine.fmu` and
//!   `target/fmu/3.0/ViscoelasticSpine.fmu`;
//! - `test`: install what a fresh machine lacks, then every check: format, lints, the FMUs, the
//!   Rust tests, the documentation build and the Python tests;
//! - `demo`: the paper's 4.5 g ramp through both FMUs with fmpy: a table, a CSV and a plot under
//!   `target/demo/`;
//! - `bench [ARGS]`: build the FMUs, then run the benchmarks (`bench/run.py ARGS` with the
//!   project's Python), which write `target/bench/`.

mod fmu;
mod shell;
mod tasks;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <fmu | test | demo | bench [ARGS]>

  fmu    build target/fmu/2.0/ViscoelasticSpine.fmu and target/fmu/3.0/ViscoelasticSpine.fmu
         (and every other FMU of the workspace next to them)
  test   install what is missing, then fmt, clippy, the FMUs, cargo test, cargo doc and pytest
  demo   build the FMUs and run the paper's 4.5 g ramp through both (writes target/demo/)
  bench  build the FMUs and run bench/run.py ARGS (writes target/bench/)
  example NAME [ARGS]
         build the FMUs and run an example: paper, fit, sweep, materials, rate (examples/NAME.py) or
         ejection (examples/ejection/run.py); they write target/examples/";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (task, rest) = match args.as_slice() {
        [task] => (task.as_str(), &[][..]),
        [task, rest @ ..] if task == "bench" || task == "example" => (task.as_str(), rest),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let result = shell::Ctx::from_env().and_then(|ctx| match task {
        "fmu" => fmu::build(&ctx).map(|_| ()),
        "test" => tasks::test(&ctx),
        "demo" => tasks::demo(&ctx),
        "bench" => tasks::bench(&ctx, rest),
        "example" => tasks::example(&ctx, rest),
        "help" | "-h" | "--help" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown task `{other}`\n{USAGE}")),
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!();
            eprintln!("xtask {task}: error: {message}");
            ExitCode::FAILURE
        }
    }
}

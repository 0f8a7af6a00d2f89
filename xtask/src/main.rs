//! Project tasks, run as `cargo xtask <task>` (an alias in `.cargo/config.toml`):
//!
//! - `fmu`: build the library for glibc 2.17 and write `target/fmu/2.0/ViscoelasticSpine.fmu` and
//!   `target/fmu/3.0/ViscoelasticSpine.fmu`;
//! - `test`: install what a fresh machine lacks, then every check: format, lints, the FMUs, the
//!   Rust tests, the documentation build and the Python tests;
//! - `demo`: the paper's 4.5 g ramp through both FMUs with fmpy: a table, a CSV and a plot under
//!   `target/demo/`.

mod fmu;
mod shell;
mod tasks;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <fmu | test | demo>

  fmu    build target/fmu/2.0/ViscoelasticSpine.fmu and target/fmu/3.0/ViscoelasticSpine.fmu
  test   install what is missing, then fmt, clippy, the FMUs, cargo test, cargo doc and pytest
  demo   build the FMUs and run the paper's 4.5 g ramp through both (writes target/demo/)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let task = match args.as_slice() {
        [task] => task.as_str(),
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let result = shell::Ctx::from_env().and_then(|ctx| match task {
        "fmu" => fmu::build(&ctx).map(|_| ()),
        "test" => tasks::test(&ctx),
        "demo" => tasks::demo(&ctx),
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

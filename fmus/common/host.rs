//! Shared by the host tests of the workspace's further FMUs (`fmus/*/tests/*_host.rs`, each
//! includes this file as `mod host`): where the packaged FMUs are, value references by name, a
//! reproducible random source and the FMI 3.0 step with its flags.
#![allow(dead_code)]

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Fmi3Error};
use fmi::traits::FmiImport;

/// The packaged FMU `id` of `version` ("2.0" or "3.0"): in the folder of
/// $VISCOELASTIC_SPINE_FMU2/3 that `cargo xtask test` sets, else in target/fmu/<version>/ as
/// `cargo xtask fmu` writes it. Without it a bare `cargo test` says so and gets `None`; with
/// VISCOELASTIC_SPINE_REQUIRE_FMUS set (xtask) a missing FMU fails the test.
pub fn fmu(version: &str, id: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let spine_env = match version {
        "2.0" => "VISCOELASTIC_SPINE_FMU2",
        _ => "VISCOELASTIC_SPINE_FMU3",
    };
    let dir = match std::env::var_os(spine_env) {
        Some(spine) => PathBuf::from(spine).parent().unwrap().to_path_buf(),
        None => match std::env::var_os("CARGO_TARGET_DIR") {
            Some(t) if PathBuf::from(&t).is_absolute() => PathBuf::from(t),
            Some(t) => root.join(t),
            None => root.join("target"),
        }
        .join("fmu")
        .join(version),
    };
    let path = dir.join(format!("{id}.fmu"));
    if path.is_file() {
        return Some(path);
    }
    if std::env::var_os("VISCOELASTIC_SPINE_REQUIRE_FMUS").is_some() {
        panic!(
            "{} does not exist (cargo xtask fmu builds it)",
            path.display()
        );
    }
    eprintln!(
        "SKIPPED: {} does not exist; run `cargo xtask fmu` first",
        path.display()
    );
    None
}

/// The value reference of the variable `name` of an FMI 2.0 description.
pub fn vr2(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// The value reference of the variable `name` of an FMI 3.0 description.
pub fn vr3(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .iter_abstract()
        .find(|v| v.name() == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference()
}

/// A linear congruential generator (Knuth's MMIX constants): uniform values in [0, 1), the same
/// sequence for a seed on every machine, so a failure reproduces.
pub struct Lcg(u64);

impl Lcg {
    pub fn new(seed: u64) -> Lcg {
        Lcg(seed)
    }

    pub fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What an FMI 3.0 step reports besides its status.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepFlags {
    pub event_handling_needed: bool,
    pub terminate: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// `fmi3DoStep(t, h)` with `noSetFMUStatePriorToCurrentPoint` true.
pub fn do_step3<I: CoSimulation>(inst: &mut I, t: f64, h: f64) -> Result<StepFlags, Fmi3Error> {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    inst.do_step(
        t,
        h,
        true,
        &mut event,
        &mut terminate,
        &mut early,
        &mut last,
    )?;
    Ok(StepFlags {
        event_handling_needed: event,
        terminate,
        early_return: early,
        last_successful_time: last,
    })
}

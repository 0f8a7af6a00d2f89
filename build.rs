//! The spine FMU's build script: `fmu_build::build_script` reads `modelDescription.xml` (the one
//! source of truth), checks it, and writes the tables included by `src/fmu.rs` and both
//! versions' descriptions to `$OUT_DIR`.

fn main() {
    fmu_build::build_script();
}

//! Reads the FMI 3.0 `modelDescription.xml` (the one source of truth), refuses it when it is
//! inconsistent, and writes to `$OUT_DIR`:
//! - `model_description.rs`: the variable table, value references, start values and the
//!   instantiation token, included by `src/fmu.rs`;
//! - `fmi3/modelDescription.xml` and `fmi2/modelDescription.xml` (the latter derived), for whoever
//!   packages the FMUs (the xtask calls `fmu_build::fmi2_description` itself as well).

use std::path::PathBuf;

fn main() {
    // Cargo fails the build on `cargo::error` and shows the message as the error.
    if let Err(e) = run() {
        println!("cargo::error={e}");
    }
}

fn run() -> Result<(), String> {
    println!("cargo::rerun-if-changed=modelDescription.xml");
    println!("cargo::rerun-if-changed=build.rs");
    let xml = std::fs::read_to_string("modelDescription.xml")
        .map_err(|e| format!("cannot read modelDescription.xml: {e}"))?;
    let tables = fmu_build::rust_tables(&xml).map_err(|e| e.to_string())?;
    let fmi2 = fmu_build::fmi2_description(&xml).map_err(|e| e.to_string())?;
    let out = PathBuf::from(std::env::var("OUT_DIR").map_err(|e| format!("OUT_DIR: {e}"))?);
    let write = |rel: &str, text: &str| -> Result<(), String> {
        let path = out.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        }
        std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    write("model_description.rs", &tables)?;
    write("fmi3/modelDescription.xml", &xml)?;
    write("fmi2/modelDescription.xml", &fmi2)?;
    Ok(())
}

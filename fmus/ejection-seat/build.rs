//! Reads this FMU's FMI 3.0 `modelDescription.xml` through `fmu-build` (the same checks as the
//! spine's), and writes to `$OUT_DIR` the Rust variable table included by `src/lib.rs` and both
//! versions' descriptions (`fmi3/` as is, `fmi2/` derived) for whoever packages the FMU.

use std::path::PathBuf;

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e}");
        println!("cargo::error={e}");
        std::process::exit(1);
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

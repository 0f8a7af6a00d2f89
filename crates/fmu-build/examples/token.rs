//! Prints the instantiation token of an FMI 3.0 description, for pasting into it after an edit:
//! `cargo run -q -p fmu-build --example token -- modelDescription.xml`.

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "modelDescription.xml".into());
    match std::fs::read_to_string(&path) {
        Ok(xml) => println!("{}", fmu_build::instantiation_token(&xml)),
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(1);
        }
    }
}

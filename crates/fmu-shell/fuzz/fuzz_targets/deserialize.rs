//! The FMU-state deserializer of the spine FMU on arbitrary bytes: it must refuse or accept
//! without crashing, reading past the end or allocating without bound. Run (stable Rust, no
//! sanitizer; new inputs go to the ignored `fuzz/corpus`, the committed seeds are only read):
//! `cd crates/fmu-shell && cargo fuzz run -s none deserialize fuzz/corpus fuzz/seeds -- -runs=100000`
//!
//! A checksum guards the format, so random bytes rarely get past it; each input is therefore
//! also tried with its checksum made right, and as the part after the instantiation token of a
//! state of this FMU (header and checksum added here), so that the parser behind them is reached.

#![no_main]

use fmu_shell::blob::{checksum, FORMAT_VERSION, MAGIC};
use fmu_shell::{check_state_bytes, Model, Version};
use libfuzzer_sys::fuzz_target;
use viscoelastic_spine::SpineModel;

fn check(bytes: &[u8]) {
    for version in [Version::Fmi2, Version::Fmi3] {
        let _ = check_state_bytes::<SpineModel>(version, bytes);
    }
}

fuzz_target!(|data: &[u8]| {
    check(data);
    if data.len() >= 8 {
        let mut fixed = data.to_vec();
        let n = fixed.len() - 8;
        let sum = checksum(&fixed[..n]);
        fixed[n..].copy_from_slice(&sum.to_le_bytes());
        check(&fixed);
    }
    let token = SpineModel::INFO.instantiation_token.as_bytes();
    let mut wrapped = Vec::with_capacity(data.len() + 64);
    wrapped.extend_from_slice(&MAGIC);
    wrapped.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    wrapped.extend_from_slice(&(token.len() as u16).to_le_bytes());
    wrapped.extend_from_slice(token);
    wrapped.extend_from_slice(data);
    let sum = checksum(&wrapped);
    wrapped.extend_from_slice(&sum.to_le_bytes());
    check(&wrapped);
});

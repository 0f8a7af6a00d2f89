//! Helpers for [`Model`](crate::Model) implementations and the physics cores behind them, free of
//! FMI types: one value in and out of the instance's slices, the state bytes of a core that keeps
//! its state as `f64`s, and the error of a step that could not be taken.

use std::fmt;

use crate::StepFailure;

/// The one value of a scalar variable that the instance passes to a setter.
pub fn one(values: &[f64]) -> Result<f64, String> {
    match values {
        [v] => Ok(*v),
        _ => Err(format!("expected 1 value, got {}", values.len())),
    }
}

/// Writes the one value of a scalar variable into the instance's slice.
pub fn put<T>(out: &mut [T], v: T) -> Result<(), String> {
    match out {
        [o] => {
            *o = v;
            Ok(())
        }
        _ => Err(format!("expected room for 1 value, got {}", out.len())),
    }
}

/// Appends a state of layout `version`: the version byte, then each number as 8 little-endian
/// bytes.
pub fn encode_numbers(out: &mut Vec<u8>, version: u8, numbers: impl IntoIterator<Item = f64>) {
    out.push(version);
    for x in numbers {
        out.extend_from_slice(&x.to_le_bytes());
    }
}

/// The `N` numbers of a state written by [`encode_numbers`] with layout `version`; refused with
/// a message that starts with `what` ("seat state ...") when the bytes are empty, of another
/// version or not exactly `N` numbers long. The numbers themselves are the caller's to check.
pub fn decode_numbers<const N: usize>(
    bytes: &[u8],
    version: u8,
    what: &str,
) -> Result<[f64; N], String> {
    let [found, rest @ ..] = bytes else {
        return Err(format!("{what} is empty"));
    };
    if *found != version {
        return Err(format!(
            "{what} has layout version {found}, this FMU reads {version}"
        ));
    }
    if rest.len() != 8 * N {
        return Err(format!(
            "{what} has {} bytes after the version, expected {}",
            rest.len(),
            8 * N
        ));
    }
    let mut x = [0.0; N];
    for (v, chunk) in x.iter_mut().zip(rest.chunks_exact(8)) {
        let mut b = [0u8; 8];
        b.copy_from_slice(chunk);
        *v = f64::from_le_bytes(b);
    }
    Ok(x)
}

/// A step that a physics core could not take; the core is unchanged.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError {
    InvalidStep(String),
    InvalidInput(String),
    NonFinite(String),
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::InvalidStep(m) | StepError::InvalidInput(m) | StepError::NonFinite(m) => {
                f.write_str(m)
            }
        }
    }
}

impl std::error::Error for StepError {}

/// A non-finite solution is Discard (the host may retry shorter); a step or an input the core
/// refuses is Error.
impl From<StepError> for StepFailure {
    fn from(e: StepError) -> StepFailure {
        match e {
            StepError::NonFinite(m) => StepFailure::Discard(m),
            StepError::InvalidStep(m) | StepError::InvalidInput(m) => StepFailure::Error(m),
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_and_bad_bytes_are_refused() {
        let mut bytes = Vec::new();
        encode_numbers(&mut bytes, 3, [1.5, -0.0, f64::MAX]);
        let x: [f64; 3] = decode_numbers(&bytes, 3, "test state").unwrap();
        assert_eq!(x.map(f64::to_bits), [1.5, -0.0, f64::MAX].map(f64::to_bits));
        let err = |b: &[u8]| decode_numbers::<3>(b, 3, "test state").unwrap_err();
        assert_eq!(err(&[]), "test state is empty");
        assert_eq!(
            err(&[2]),
            "test state has layout version 2, this FMU reads 3"
        );
        assert_eq!(
            err(&bytes[..bytes.len() - 1]),
            "test state has 23 bytes after the version, expected 24"
        );
    }

    #[test]
    fn one_value_in_and_out() {
        assert_eq!(one(&[2.0]), Ok(2.0));
        assert_eq!(one(&[]), Err("expected 1 value, got 0".into()));
        let mut out = [0i64; 2];
        assert_eq!(
            put(&mut out, 1),
            Err("expected room for 1 value, got 2".into())
        );
    }

    #[test]
    fn non_finite_is_discard_the_rest_error() {
        let f = |e: StepError| StepFailure::from(e);
        assert_eq!(
            f(StepError::NonFinite("a".into())),
            StepFailure::Discard("a".into())
        );
        assert_eq!(
            f(StepError::InvalidStep("b".into())),
            StepFailure::Error("b".into())
        );
        assert_eq!(
            f(StepError::InvalidInput("c".into())),
            StepFailure::Error("c".into())
        );
    }
}

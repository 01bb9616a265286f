//! Range checks of the numbers a file or a flag gives: finite, and in the
//! physical range the key needs (a positive radius, a non-negative bound),
//! each refusal naming the key and its place.

use std::ops::Range;

use super::{Located, Source};

/// What a number must satisfy besides being finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Need {
    /// Any finite number.
    Finite,
    /// `> 0`.
    Positive,
    /// `>= 0`.
    NonNegative,
}

impl Need {
    /// Whether `value` satisfies the need (finiteness included).
    pub fn holds(self, value: f64) -> bool {
        value.is_finite()
            && match self {
                Need::Finite => true,
                Need::Positive => value > 0.0,
                Need::NonNegative => value >= 0.0,
            }
    }

    /// The requirement as written in messages.
    pub fn text(self) -> String {
        match self {
            Need::Finite => "a finite number".into(),
            Need::Positive => "a positive finite number".into(),
            Need::NonNegative => "a finite number >= 0".into(),
        }
    }
}

/// `Ok(value)` when it satisfies `need`; otherwise an error at `span`:
/// "`key` must be ..., got ...".
pub fn check(
    source: &Source,
    span: Range<usize>,
    key: &str,
    value: f64,
    need: Need,
) -> Result<f64, Located> {
    if need.holds(value) {
        Ok(value)
    } else {
        Err(source.error_at(
            span,
            format!("`{key}` must be {}, got {value}", need.text()),
        ))
    }
}

/// [`check`] for an optional value.
pub fn check_opt(
    source: &Source,
    span: Range<usize>,
    key: &str,
    value: Option<f64>,
    need: Need,
) -> Result<(), Located> {
    value.map_or(Ok(()), |v| check(source, span, key, v, need).map(|_| ()))
}

/// [`check`] for every component of a list (`key[i]`, from 1 in messages).
pub fn check_all(
    source: &Source,
    span: Range<usize>,
    key: &str,
    values: &[f64],
    need: Need,
) -> Result<(), Located> {
    for (i, &v) in values.iter().enumerate() {
        check(source, span.clone(), &format!("{key}[{}]", i + 1), v, need)?;
    }
    Ok(())
}

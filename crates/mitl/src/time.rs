//! Exact, non-negative rational time values (Def. 2.9: τ(l) ∈ ℚ≥0).
//!
//! Timestamps, interval bounds and transition weights are compared exactly,
//! so they are rationals, never floats. The numerator and denominator are
//! `i128`; every operation that could overflow is checked and reports it
//! instead of wrapping or panicking.

use std::fmt;
use std::str::FromStr;

use num_integer::Integer;
use num_rational::Ratio;
use num_traits::{CheckedAdd, CheckedMul, CheckedSub, Zero};

/// Why a text is not a time value.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TimeError {
    /// The text is not a decimal (`2`, `1.25`) or a fraction (`3/2`).
    #[error("`{0}` is not a time value: write a non-negative decimal like `1.5` or a fraction like `3/2`")]
    Syntax(String),
    /// A fraction with denominator zero.
    #[error("`{0}` has a zero denominator")]
    ZeroDenominator(String),
    /// The value does not fit the exact representation.
    #[error("`{0}` is too large or too precise to represent exactly")]
    Overflow(String),
    /// A negative value where time must be non-negative.
    #[error("time values must be non-negative, got `{0}`")]
    Negative(String),
}

/// A non-negative rational time value.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Time(Ratio<i128>);

impl Time {
    /// Zero.
    pub const ZERO: Time = Time(Ratio::new_raw(0, 1));

    /// The whole number `n`.
    pub fn from_integer(n: u64) -> Time {
        Time(Ratio::from_integer(i128::from(n)))
    }

    /// `numer / denom`, or `None` when `denom` is zero.
    pub fn from_fraction(numer: u64, denom: u64) -> Option<Time> {
        (denom != 0).then(|| Time(Ratio::new(i128::from(numer), i128::from(denom))))
    }

    /// The reduced numerator.
    pub fn numer(&self) -> i128 {
        *self.0.numer()
    }

    /// The reduced (positive) denominator.
    pub fn denom(&self) -> i128 {
        *self.0.denom()
    }

    /// Whether this is zero.
    pub fn is_zero(&self) -> bool {
        self.0.is_zero()
    }

    /// `self + other`, or `None` on overflow.
    pub fn checked_add(&self, other: &Time) -> Option<Time> {
        self.0.checked_add(&other.0).map(Time)
    }

    /// `self - other`, or `None` when negative or on overflow.
    pub fn checked_sub(&self, other: &Time) -> Option<Time> {
        let d = self.0.checked_sub(&other.0)?;
        (d >= Ratio::zero()).then_some(Time(d))
    }

    /// `self * n`, or `None` on overflow.
    pub fn checked_mul_int(&self, n: u64) -> Option<Time> {
        self.0
            .checked_mul(&Ratio::from_integer(i128::from(n)))
            .map(Time)
    }

    /// `self` expressed in ticks of `1/denom`, when exact and representable.
    ///
    /// Used to move a whole problem onto integers once its common denominator
    /// is known (see [`common_denominator`]).
    pub fn to_ticks(&self, denom: i128) -> Option<i128> {
        if denom <= 0 || denom % self.denom() != 0 {
            return None;
        }
        self.numer().checked_mul(denom / self.denom())
    }

    /// `ticks / denom`: the inverse of [`Time::to_ticks`]; `None` when
    /// `denom` is not positive.
    pub fn from_ticks(ticks: u64, denom: i128) -> Option<Time> {
        (denom > 0).then(|| Time(Ratio::new(i128::from(ticks), denom)))
    }

    /// An approximation for plotting and reporting, never for semantics.
    pub fn to_f64(&self) -> f64 {
        self.numer() as f64 / self.denom() as f64
    }
}

/// The least common multiple of the denominators of `times`, or `None` on overflow.
pub fn common_denominator<'a>(times: impl IntoIterator<Item = &'a Time>) -> Option<i128> {
    let mut l: i128 = 1;
    for t in times {
        let d = t.denom();
        let g = l.gcd(&d);
        l = (l / g).checked_mul(d)?;
    }
    Some(l)
}

impl FromStr for Time {
    type Err = TimeError;

    /// Parses `7`, `1.25`, `.5`, `3/2` (surrounding whitespace allowed).
    fn from_str(text: &str) -> Result<Time, TimeError> {
        let s = text.trim();
        let syntax = || TimeError::Syntax(text.to_string());
        let overflow = || TimeError::Overflow(text.to_string());
        if let Some(rest) = s.strip_prefix('-') {
            if rest.parse::<Time>().is_ok_and(|t| t.is_zero()) {
                return Ok(Time::ZERO);
            }
            return Err(TimeError::Negative(text.to_string()));
        }
        let digits = |d: &str| !d.is_empty() && d.bytes().all(|b| b.is_ascii_digit());
        let int = |d: &str| d.parse::<i128>().map_err(|_| overflow());
        if let Some((n, d)) = s.split_once('/') {
            let (n, d) = (n.trim(), d.trim());
            if !digits(n) || !digits(d) {
                return Err(syntax());
            }
            let (n, d) = (int(n)?, int(d)?);
            if d == 0 {
                return Err(TimeError::ZeroDenominator(text.to_string()));
            }
            return Ok(Time(Ratio::new(n, d)));
        }
        let (whole, frac) = match s.split_once('.') {
            Some((w, f)) if digits(f) && (w.is_empty() || digits(w)) => (w, f),
            None if digits(s) => (s, ""),
            _ => return Err(syntax()),
        };
        let frac = frac.trim_end_matches('0');
        let scale = u32::try_from(frac.len())
            .ok()
            .and_then(|e| 10i128.checked_pow(e))
            .ok_or_else(overflow)?;
        let whole = if whole.is_empty() { 0 } else { int(whole)? };
        let frac = if frac.is_empty() { 0 } else { int(frac)? };
        let numer = whole
            .checked_mul(scale)
            .and_then(|w| w.checked_add(frac))
            .ok_or_else(overflow)?;
        Ok(Time(Ratio::new(numer, scale)))
    }
}

impl fmt::Display for Time {
    /// Integers as `3`, finite decimals as `1.25`, other rationals as `1/3`.
    /// `parse(display(t)) == t` for every `t`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (n, d) = (self.numer(), self.denom());
        if d == 1 {
            return write!(f, "{n}");
        }
        let mut rest = d;
        let (mut twos, mut fives) = (0u32, 0u32);
        while rest % 2 == 0 {
            rest /= 2;
            twos += 1;
        }
        while rest % 5 == 0 {
            rest /= 5;
            fives += 1;
        }
        let places = twos.max(fives);
        let scaled = 10i128
            .checked_pow(places)
            .and_then(|p| n.checked_mul(p / d));
        match (rest, scaled) {
            (1, Some(scaled)) => {
                let p = 10i128.pow(places);
                let frac = format!("{:0width$}", scaled % p, width = places as usize);
                write!(f, "{}.{}", scaled / p, frac)
            }
            _ => write!(f, "{n}/{d}"),
        }
    }
}

impl fmt::Debug for Time {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Time {
        s.parse().expect("valid time")
    }

    #[test]
    fn parses_decimals_and_fractions_exactly() {
        assert_eq!(t("1.2"), Time::from_fraction(6, 5).expect("nonzero"));
        assert_eq!(t("3/2"), t("1.5"));
        assert_eq!(t(".5"), t("1/2"));
        assert_eq!(t("10"), Time::from_integer(10));
        assert_eq!(t("2.500"), t("5/2"));
        assert_eq!(t("-0"), Time::ZERO);
    }

    #[test]
    fn rejects_malformed_values() {
        for bad in [
            "", ".", "1.", "abc", "1/0", "-1", "1e3", "1/2/3", "1..2", "+1",
        ] {
            assert!(bad.parse::<Time>().is_err(), "{bad} should be rejected");
        }
        let huge = "9".repeat(60);
        assert!(matches!(huge.parse::<Time>(), Err(TimeError::Overflow(_))));
    }

    #[test]
    fn display_round_trips() {
        for s in ["0", "3", "1.2", "1/3", "7/6", "0.125", "123456789/1000"] {
            let v = t(s);
            assert_eq!(t(&v.to_string()), v, "{s}");
        }
        assert_eq!(t("6/5").to_string(), "1.2");
        assert_eq!(t("2/3").to_string(), "2/3");
    }

    #[test]
    fn ticks_use_common_denominator() {
        let ts = [t("1/2"), t("1/3"), t("2")];
        let d = common_denominator(&ts).expect("small");
        assert_eq!(d, 6);
        let ticks: Vec<_> = ts.iter().map(|x| x.to_ticks(d)).collect();
        assert_eq!(ticks, vec![Some(3), Some(2), Some(12)]);
    }
}

//! Time values as users write them in JSON and TOML: numbers or strings.
//!
//! A string (`"5/2"`, `"0.1"`) is read exactly. A number is read through its
//! shortest decimal representation, which gives back the literal as written
//! for every decimal of up to 15 significant digits (`0.1` is exactly 1/10);
//! for more digits, write a string.

use std::fmt;

use mitl::Time;
use serde::de::{self, Deserializer, Visitor};

/// A [`Time`] read from a number or a string.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TimeValue(pub Time);

impl<'de> serde::Deserialize<'de> for TimeValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<TimeValue, D::Error> {
        d.deserialize_any(TimeVisitor)
    }
}

struct TimeVisitor;

impl TimeVisitor {
    fn parse<E: de::Error>(text: &str) -> Result<TimeValue, E> {
        text.parse().map(TimeValue).map_err(E::custom)
    }
}

impl Visitor<'_> for TimeVisitor {
    type Value = TimeValue;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a non-negative time: a number, or a string like \"5/2\"")
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<TimeValue, E> {
        Ok(TimeValue(Time::from_integer(v)))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<TimeValue, E> {
        Self::parse(&v.to_string())
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<TimeValue, E> {
        if !v.is_finite() {
            return Err(E::custom(format!("{v} is not a time value")));
        }
        Self::parse(&v.to_string())
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<TimeValue, E> {
        Self::parse(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(serde::Deserialize)]
    struct T {
        t: TimeValue,
    }

    #[test]
    fn numbers_and_strings_are_exact() {
        let t: T = serde_json::from_str(r#"{"t": 0.1}"#).expect("json");
        assert_eq!(t.t.0, "1/10".parse().expect("time"));
        let t: T = toml::from_str("t = 2.5").expect("toml");
        assert_eq!(t.t.0, "5/2".parse().expect("time"));
        let t: T = serde_json::from_str(r#"{"t": "1/3"}"#).expect("json");
        assert_eq!(t.t.0.to_string(), "1/3");
        assert!(serde_json::from_str::<T>(r#"{"t": -1}"#).is_err());
        assert!(serde_json::from_str::<T>(r#"{"t": "x"}"#).is_err());
    }
}

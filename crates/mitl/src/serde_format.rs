//! Serde support (feature `serde`): [`Time`], [`Letter`] and [`TimedWord`]
//! in the word format of `marmot check --word` (README.md, `marmot check --help`):
//!
//! ```json
//! {"prefix": [{"props": ["green"], "time": 0}, {"time": "3/2"}],
//!  "cycle": [{"props": ["red"], "time": 2}], "period": 3}
//! ```
//!
//! `cycle` and `period` are absent for a finite word; cycle times are those
//! of the first repetition (Def. 2.10's lasso). A time reads from a number
//! or a string (`"5/2"`, `"0.1"`), exactly: a number through its shortest
//! decimal representation, which gives back the literal as written for
//! every decimal of up to 15 significant digits (`0.1` is exactly 1/10); a
//! time writes as its exact string. Reading validates as [`TimedWord::finite`]
//! and [`TimedWord::lasso`] do (Def. 2.9), so a word read is a word.

use std::fmt;

use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};

use crate::time::Time;
use crate::word::{Letter, TimedWord};

impl Serialize for Time {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Time {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Time, D::Error> {
        d.deserialize_any(TimeVisitor)
    }
}

struct TimeVisitor;

impl TimeVisitor {
    fn parse<E: de::Error>(text: &str) -> Result<Time, E> {
        text.parse().map_err(E::custom)
    }
}

impl Visitor<'_> for TimeVisitor {
    type Value = Time;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a non-negative time: a number, or a string like \"5/2\"")
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Time, E> {
        Ok(Time::from_integer(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Time, E> {
        Self::parse(&v.to_string())
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Time, E> {
        if !v.is_finite() {
            return Err(E::custom(format!("{v} is not a time value")));
        }
        Self::parse(&v.to_string())
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Time, E> {
        Self::parse(v)
    }
}

/// A word as written.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Written<L> {
    #[serde(default = "Vec::new")]
    prefix: Vec<L>,
    #[serde(skip_serializing_if = "Option::is_none")]
    cycle: Option<Vec<L>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    period: Option<Time>,
}

impl Serialize for TimedWord {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        Written {
            prefix: self.prefix().iter().collect(),
            cycle: self.cycle().map(|c| c.letters().iter().collect()),
            period: self.cycle().map(|c| c.period()),
        }
        .serialize(s)
    }
}

impl<'de> Deserialize<'de> for TimedWord {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<TimedWord, D::Error> {
        let written = Written::<Letter>::deserialize(d)?;
        let word = match (written.cycle, written.period) {
            (None, None) => TimedWord::finite(written.prefix),
            (Some(cycle), Some(period)) => TimedWord::lasso(written.prefix, cycle, period),
            (Some(_), None) => {
                return Err(de::Error::custom("a word with a `cycle` needs a `period`"))
            }
            (None, Some(_)) => {
                return Err(de::Error::custom("a word with a `period` needs a `cycle`"))
            }
        };
        word.map_err(de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<TimedWord, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
    }

    #[test]
    fn times_read_exactly_from_numbers_and_strings() {
        let t = |text: &str| serde_json::from_str::<Time>(text).map_err(|e| e.to_string());
        assert_eq!(t("0.1"), Ok("1/10".parse().expect("time")));
        assert_eq!(t(r#""1/3""#).map(|t| t.to_string()), Ok("1/3".into()));
        assert_eq!(t("7"), Ok(Time::from_integer(7u64)));
        assert!(t("-1").is_err() && t(r#""x""#).is_err());
    }

    #[test]
    fn words_round_trip_in_the_documented_format() {
        let text =
            r#"{"prefix": [{"props": ["a"], "time": 0}], "cycle": [{"time": "1/2"}], "period": 1}"#;
        let word = read(text).expect("a lasso");
        assert_eq!(
            word.cycle().map(|c| c.period().to_string()),
            Some("1".into())
        );
        let written = serde_json::to_string(&word).expect("writes");
        assert_eq!(
            written,
            r#"{"prefix":[{"props":["a"],"time":"0"}],"cycle":[{"props":[],"time":"0.5"}],"period":"1"}"#
        );
        assert_eq!(read(&written), Ok(word));
        let finite =
            read(r#"{"prefix": [{"time": 0}, {"props": ["b"], "time": 2.5}]}"#).expect("finite");
        assert!(finite.is_finite());
        assert_eq!(
            serde_json::to_string(&finite).expect("writes"),
            r#"{"prefix":[{"props":[],"time":"0"},{"props":["b"],"time":"2.5"}]}"#
        );
    }

    #[test]
    fn what_is_no_word_is_refused_with_the_reason() {
        let e = read(r#"{"prefix": [], "period": 1}"#).expect_err("no cycle");
        assert!(
            e.starts_with("a word with a `period` needs a `cycle`"),
            "{e}"
        );
        let e = read(r#"{"letters": []}"#).expect_err("unknown key");
        assert!(e.starts_with("unknown field `letters`"), "{e}");
        let e = read(r#"{"prefix": [{"time": 1}, {"time": 1}]}"#).expect_err("not increasing");
        assert!(!e.is_empty());
        let e = read(r#"{"prefix": [{"time": 0, "prop": []}]}"#).expect_err("unknown letter key");
        assert!(e.starts_with("unknown field `prop`"), "{e}");
    }
}

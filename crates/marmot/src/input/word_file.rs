//! The timed-word file format (JSON, TOML also accepted):
//! `{"prefix": [{"props": ["green"], "time": 0}, ...], "cycle": [...], "period": 3}`,
//! with `cycle` and `period` absent for a finite word. Cycle times are those
//! of the first repetition.

use mitl::{Letter, TimedWord};
use serde::Deserialize;
use serde_json::{json, Value};

use super::time_value::TimeValue;

/// A word as written, before validation.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWord {
    /// The finite prefix (or the whole finite word).
    #[serde(default)]
    pub prefix: Vec<RawLetter>,
    /// The letters of the cycle's first repetition.
    pub cycle: Option<Vec<RawLetter>>,
    /// The time between repetitions of the cycle.
    pub period: Option<TimeValue>,
}

/// One letter as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLetter {
    /// The propositions that hold.
    #[serde(default)]
    pub props: Vec<String>,
    /// When.
    pub time: TimeValue,
}

impl RawLetter {
    fn letter(&self) -> Letter {
        Letter::new(self.props.iter().cloned(), self.time.0)
    }
}

impl RawWord {
    /// The validated word; the message says what is wrong.
    pub fn build(&self) -> Result<TimedWord, String> {
        let prefix: Vec<Letter> = self.prefix.iter().map(RawLetter::letter).collect();
        let word = match (&self.cycle, self.period) {
            (None, None) => TimedWord::finite(prefix),
            (Some(cycle), Some(period)) => TimedWord::lasso(
                prefix,
                cycle.iter().map(RawLetter::letter).collect(),
                period.0,
            ),
            (Some(_), None) => return Err("a word with a `cycle` needs a `period`".into()),
            (None, Some(_)) => return Err("a word with a `period` needs a `cycle`".into()),
        };
        word.map_err(|e| e.to_string())
    }
}

/// A word in the file format, times as exact strings.
pub fn word_to_json(word: &TimedWord) -> Value {
    let letters = |ls: &[Letter]| -> Vec<Value> {
        ls.iter()
            .map(|l| json!({"props": l.props, "time": l.time.to_string()}))
            .collect()
    };
    let mut out = json!({"prefix": letters(word.prefix())});
    if let Some(cycle) = word.cycle() {
        out["cycle"] = Value::Array(letters(cycle.letters()));
        out["period"] = Value::String(cycle.period().to_string());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_lassos_and_finite_words() {
        let raw: RawWord = serde_json::from_str(
            r#"{"prefix": [{"props": ["a"], "time": 0}], "cycle": [{"time": "1/2"}], "period": 1}"#,
        )
        .expect("json");
        let word = raw.build().expect("valid");
        assert_eq!(
            word.cycle().map(|c| c.period().to_string()),
            Some("1".into())
        );
        assert_eq!(
            word_to_json(&word)["cycle"][0]["time"],
            Value::String("0.5".into())
        );
        let raw: RawWord = serde_json::from_str(r#"{"prefix": [], "period": 1}"#).expect("json");
        assert_eq!(
            raw.build().expect_err("no cycle"),
            "a word with a `period` needs a `cycle`"
        );
    }
}

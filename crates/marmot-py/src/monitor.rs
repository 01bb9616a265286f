//! Checking one formula against many words: the monitor (Def. 2.14) is
//! built once, as `marmot check --batch` does for a repeated formula.

use mitl::{Formula, Monitor, Semantics, TimedWord, Verdict};
use serde_json::Value;

use crate::{word, Error};

/// The most words one batch checks unless told otherwise (`max_words`).
pub const MAX_WORDS: usize = 1_000_000;

/// A formula's monitor under one semantics.
pub struct Checker {
    monitor: Monitor,
}

impl Checker {
    /// The monitor of `formula` under `semantics`.
    pub fn new(formula: &Formula, semantics: Semantics) -> Checker {
        Checker {
            monitor: Monitor::new(formula, semantics),
        }
    }

    /// The verdict on `word`.
    pub fn check(&self, word: &TimedWord) -> Result<Verdict, Error> {
        self.monitor
            .check(word)
            .map_err(|e| Error(format!("word: {e}")))
    }

    /// The verdict on a word in the JSON word format.
    pub fn check_json(&self, value: Value) -> Result<Verdict, Error> {
        self.check(&word::word(value)?)
    }

    /// The verdicts on `words`, at most `max_words` of them; an error names
    /// the (0-based) index of the word it is about.
    pub fn check_all(
        &self,
        words: impl IntoIterator<Item = Result<Value, Error>>,
        max_words: usize,
    ) -> Result<Vec<Verdict>, Error> {
        let mut verdicts = Vec::new();
        for (i, value) in words.into_iter().enumerate() {
            if i >= max_words {
                return Err(Error(format!(
                    "more than {max_words} words in one batch; max_words raises the limit"
                )));
            }
            let verdict = value
                .and_then(|v| self.check_json(v))
                .map_err(|e| Error(format!("word {i}: {e}")))?;
            verdicts.push(verdict);
        }
        Ok(verdicts)
    }

    /// The semantics the monitor evaluates under.
    pub fn semantics(&self) -> Semantics {
        self.monitor.semantics()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::formula::parse;
    use serde_json::json;

    /// w₂ of Example 5.1: red at 2.5, 5, 7.5, ...
    fn w2() -> Value {
        json!({"prefix": [{"time": 0}], "cycle": [{"time": 2}, {"props": ["red"], "time": 2.5}], "period": 2.5})
    }

    #[test]
    fn example_5_1_no_red_within_2_holds_only_strictly() {
        let phi = parse("G (red -> G[0,2] !red)").expect("parses");
        let weak = Checker::new(&phi, Semantics::Weak);
        let strict = Checker::new(&phi, Semantics::Strict);
        assert_eq!(weak.check_json(w2()), Ok(Verdict::Violated));
        assert_eq!(strict.check_json(w2()), Ok(Verdict::Satisfied));
    }

    #[test]
    fn a_batch_stops_at_its_limit_and_names_the_bad_word() {
        let checker = Checker::new(&parse("F a").expect("parses"), Semantics::Weak);
        let words = || (0..3).map(|_| Ok(json!([{"props": ["a"], "time": 0}])));
        assert_eq!(
            checker.check_all(words(), 3),
            Ok(vec![Verdict::Satisfied; 3])
        );
        let e = checker.check_all(words(), 2).expect_err("over the limit");
        assert!(e.0.contains("max_words"), "{e}");
        let bad = [Ok(json!([{"time": 0}])), Ok(json!({"period": 1}))];
        let e = checker.check_all(bad, 10).expect_err("second is bad");
        assert!(e.0.starts_with("word 1: word: "), "{e}");
    }
}

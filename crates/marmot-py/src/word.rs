//! Timed words in the JSON word format of `marmot check --word`
//! (`{"prefix": [{"props": [...], "time": 0}, ...], "cycle": [...], "period": 3}`),
//! or a bare list of letters for a finite word.

use marmot::input::word_file::word_to_json;
use mitl::TimedWord;
use serde::Deserialize;
use serde_json::{json, Value};

use crate::Error;

/// The validated word of `value`; a list is the prefix of a finite word.
pub fn word(value: Value) -> Result<TimedWord, Error> {
    let value = match value {
        Value::Array(letters) => json!({ "prefix": letters }),
        other => other,
    };
    TimedWord::deserialize(value).map_err(|e| Error(format!("word: {e}")))
}

/// `word` in the file format, times as exact strings.
pub fn to_json(word: &TimedWord) -> Value {
    word_to_json(word)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_is_a_finite_word() {
        let w = word(json!([{"props": ["a"], "time": 0}, {"time": "1/2"}])).expect("valid");
        assert!(w.is_finite());
        assert_eq!(w.prefix().len(), 2);
    }

    #[test]
    fn a_lasso_round_trips() {
        let v = json!({"prefix": [], "cycle": [{"props": ["a"], "time": "0"}], "period": "3/2"});
        let w = word(v).expect("valid");
        assert_eq!(to_json(&w)["period"], json!("1.5"));
    }

    #[test]
    fn bad_words_say_what_is_wrong() {
        let e = word(json!({"prefix": [], "period": 1})).expect_err("no cycle");
        assert_eq!(e.0, "word: a word with a `period` needs a `cycle`");
        let e = word(json!({"letters": []})).expect_err("unknown key");
        assert!(e.0.starts_with("word: unknown field `letters`"), "{e}");
    }
}

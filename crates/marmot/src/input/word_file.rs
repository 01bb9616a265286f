//! The timed-word file format (JSON, TOML also accepted):
//! `{"prefix": [{"props": ["green"], "time": 0}, ...], "cycle": [...], "period": 3}`,
//! with `cycle` and `period` absent for a finite word; cycle times are those
//! of the first repetition. Read and written by `mitl`'s serde support
//! (its feature `serde`): a [`TimedWord`] deserializes from it, validated.

use mitl::TimedWord;
use serde_json::Value;

/// A word in the file format, times as exact strings.
pub fn word_to_json(word: &TimedWord) -> Value {
    // A word serializes to string keys, strings and arrays only: nothing
    // that `to_value` refuses.
    serde_json::to_value(word).unwrap_or_default()
}

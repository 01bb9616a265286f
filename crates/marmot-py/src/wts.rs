//! Runs of a weighted transition system (Def. 2.11) as timed words, read as
//! `marmot check --wts FILE --run RUN` reads them
//! ([`marmot::commands::check::run_word`]).

use marmot::input::wts_file::RawWts;
use mitl::TimedWord;
use serde::Deserialize;
use serde_json::Value;

use crate::Error;

/// The timed word of the run `run` (a name of `wts`'s `runs`, or an inline
/// run such as `"s0 s1 (s2 s0)"`) of `wts`, given in the WTS file format.
///
/// # Errors
/// A WTS that is not one (`wts: ...`), or a run that is not one of it (`run ...`).
pub fn run_word(wts: Value, run: &str) -> Result<TimedWord, Error> {
    let raw = RawWts::deserialize(wts).map_err(|e| Error(format!("wts: {e}")))?;
    let built = raw.build().map_err(|e| Error(format!("wts: {e}")))?;
    Ok(marmot::commands::check::run_word(&raw, &built, run, "run")?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Example 5.1's agent 2: pi1 -2-> pi2 -0.5-> pi3(red) -2-> pi2.
    fn wts() -> Value {
        json!({
            "initial": ["pi1"],
            "states": {"pi1": [], "pi2": [], "pi3": ["red"]},
            "transitions": [
                {"from": "pi1", "to": "pi2", "weight": 2},
                {"from": "pi2", "to": "pi3", "weight": 0.5},
                {"from": "pi3", "to": "pi2", "weight": 2},
            ],
            "runs": {"r": {"prefix": ["pi1"], "cycle": ["pi2", "pi3"]}},
        })
    }

    #[test]
    fn a_named_run_is_its_timed_word() {
        let w = run_word(wts(), "r").expect("a run");
        assert!(!w.is_finite());
        assert_eq!(crate::word::to_json(&w)["period"], json!("2.5"));
    }

    #[test]
    fn bad_runs_and_systems_are_named() {
        let e = run_word(wts(), "pi1 pi3").expect_err("no such transition");
        assert!(e.0.starts_with("run `pi1 pi3`: "), "{e}");
        let e = run_word(json!({"initial": []}), "r").expect_err("no states");
        assert!(e.0.starts_with("wts: "), "{e}");
    }
}

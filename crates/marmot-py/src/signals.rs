//! Timed words from sampled signals, as `marmot check --log` reads them:
//! the signals are written as the CSV text Marmot writes its own traces in
//! ([`marmot::report::csv::csv`], shortest round-trip digits) and read back
//! by the log reader ([`Log::from_csv`]), the propositions defined by
//! predicates over the columns ([`Proposition`]); one letter per sample
//! (Def. 2.10). No second reader: the word is the one the command line
//! reads from the same numbers in a CSV file.

use std::path::Path;

use marmot::input::log::word::{word, Proposition};
use marmot::input::log::Log;
use marmot::input::Source;
use mitl::TimedWord;

use crate::Error;

/// The name messages give the signals; line `k + 2` of it is sample `k`
/// (line 1 is the header).
const SIGNALS: &str = "<signals>";

/// The timed word of `signals` (name, samples), timed by the signal `time`,
/// under `predicates` (name, predicate over the signals' names), at most
/// `max_samples` samples.
///
/// # Errors
/// Signals of unequal lengths or no signal; what `marmot check --log`
/// reports for the same CSV (a time that does not increase, a missing time
/// column, more than `max_samples` samples), located as `<signals>:LINE:COL`;
/// a bad predicate, named by its definition `NAME=PREDICATE` and column.
pub fn word_of(
    signals: &[(String, Vec<f64>)],
    predicates: &[(String, String)],
    time: &str,
    max_samples: usize,
) -> Result<TimedWord, Error> {
    let log = log_of(signals, time, max_samples)?;
    word_under(&log, SIGNALS, predicates)
}

/// The log file at `path` as `marmot check --log PATH [--topic T] [--time
/// C]` reads it: CSV timed by its column `time` (default `t`), or the topic
/// `topic` of an MCAP file, timed by its log times; at most `max_samples`
/// samples.
///
/// # Errors
/// Those of `marmot check --log`, in its words.
pub fn read_log(
    path: &Path,
    topic: Option<&str>,
    time: Option<&str>,
    max_samples: usize,
) -> Result<Log, Error> {
    Ok(marmot::commands::check::read_log(path, topic, time, max_samples)?.0)
}

/// The timed word of the log file at `path` ([`read_log`]) under
/// `predicates`, as `marmot check --log --prop` reads it.
///
/// # Errors
/// Those of [`read_log`], and a bad predicate, named by its definition.
pub fn log_word(
    path: &Path,
    topic: Option<&str>,
    time: Option<&str>,
    predicates: &[(String, String)],
    max_samples: usize,
) -> Result<TimedWord, Error> {
    let log = read_log(path, topic, time, max_samples)?;
    word_under(&log, &path.display().to_string(), predicates)
}

/// The word of `log` (named `name` in messages) under `predicates`.
fn word_under(log: &Log, name: &str, predicates: &[(String, String)]) -> Result<TimedWord, Error> {
    let props = predicates
        .iter()
        .map(|(name, predicate)| {
            Proposition::parse(&format!("{name}={predicate}"), &log.columns)
                .map_err(|e| Error(format!("predicates: {e}")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    word(log, &props).map_err(|e| Error(format!("{name}: {e}")))
}

/// The signals as a log: written as CSV and read as `--log` reads a file.
fn log_of(signals: &[(String, Vec<f64>)], time: &str, max_samples: usize) -> Result<Log, Error> {
    let Some((first, samples)) = signals.first() else {
        return Err(Error(format!(
            "{SIGNALS}: no signal; give at least `{time}`"
        )));
    };
    if let Some((name, other)) = signals.iter().find(|(_, s)| s.len() != samples.len()) {
        return Err(Error(format!(
            "{SIGNALS}: `{name}` has {} samples, `{first}` has {}",
            other.len(),
            samples.len()
        )));
    }
    if samples.len() > max_samples {
        return Err(Error(format!(
            "{SIGNALS}: {} samples, more than {max_samples}; raise the limit with max_samples",
            samples.len()
        )));
    }
    let header: Vec<&str> = signals.iter().map(|(n, _)| n.as_str()).collect();
    let rows = (0..samples.len()).map(|k| signals.iter().map(|(_, s)| s[k]).collect());
    let text = marmot::report::csv::csv(&header, rows);
    let source = Source {
        name: SIGNALS.to_string(),
        dir: ".".into(),
        text,
    };
    Ok(Log::from_csv(&source, time, max_samples)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signals(t: &[f64], dist: &[f64]) -> Vec<(String, Vec<f64>)> {
        vec![("t".into(), t.to_vec()), ("dist".into(), dist.to_vec())]
    }

    fn near() -> Vec<(String, String)> {
        vec![("near".into(), "dist < 0.3".into())]
    }

    #[test]
    fn one_letter_per_sample_at_its_exact_time() {
        let w = word_of(
            &signals(&[0.0, 0.1, 0.25], &[1.0, 0.2, f64::NAN]),
            &near(),
            "t",
            10,
        )
        .expect("a word");
        let letters: Vec<(String, usize)> = w
            .prefix()
            .iter()
            .map(|l| (l.time.to_string(), l.props.len()))
            .collect();
        assert_eq!(
            letters,
            [("0".into(), 0), ("0.1".into(), 1), ("0.25".into(), 0)]
        );
    }

    #[test]
    fn bad_signals_are_named_and_located() {
        let e = |s: &[(String, Vec<f64>)], p: &[(String, String)], max| {
            word_of(s, p, "t", max).expect_err("bad").0
        };
        let uneven = e(&signals(&[0.0, 1.0], &[1.0]), &near(), 10);
        assert_eq!(uneven, "<signals>: `dist` has 1 samples, `t` has 2");
        let back = e(&signals(&[0.0, 1.0, 0.5], &[1.0; 3]), &near(), 10);
        assert!(
            back.starts_with("<signals>:4:1: time 0.5 does not increase"),
            "{back}"
        );
        let many = e(&signals(&[0.0, 1.0], &[1.0; 2]), &near(), 1);
        assert!(
            many.contains("more than 1; raise the limit with max_samples"),
            "{many}"
        );
        let bad = e(
            &signals(&[0.0], &[1.0]),
            &[("near".into(), "dst < 1".into())],
            10,
        );
        assert!(
            bad.starts_with("predicates: `near=dst < 1`, column 6: unknown"),
            "{bad}"
        );
        let untimed = e(&[("dist".into(), vec![1.0])], &near(), 10);
        assert!(untimed.contains("no time column `t`"), "{untimed}");
    }
}

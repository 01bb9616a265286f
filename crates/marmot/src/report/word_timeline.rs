//! The timeline of a timed word (Def. 2.10): when each atom of the formulas
//! checked on it holds. `marmot check`, the monitor and the timed-plan
//! kinds write it as a figure; every kind that checks formulas puts its
//! words on the report page too, one mark per letter with the formula's
//! verdict ([`Word`]).
//!
//! MITL's pointwise semantics (Def. 2.14) looks at a word only at its letters'
//! instants. To make those visible, letter `l`'s propositions are drawn over
//! `[τ(l), τ(l+1))`; the last letter of a finite word is drawn as an instant.
//! A lasso is unrolled a few periods past its prefix, and at least as far as
//! the largest interval bound of the formulas, so that every window the
//! formulas look through fits on the figure.

use std::collections::BTreeSet;

use mitl::{Formula, Letter, Time, TimedWord, Upper};
use serde::Serialize;

use super::figure::Timeline;

/// How many repetitions of a cycle are drawn at least.
const PERIODS: u64 = 3;
/// The most letters drawn: more would not be told apart on 900 px anyway.
const MAX_LETTERS: usize = 1000;

/// The timeline of `word` with a row per atom of `formulas`.
///
/// `None` when the formulas have no atom, or when unrolling the word overflows
/// exact time: there is then nothing worth drawing.
pub fn word_timeline(title: &str, word: &TimedWord, formulas: &[&Formula]) -> Option<Timeline> {
    let atoms: BTreeSet<&str> = formulas.iter().flat_map(|f| f.atoms()).collect();
    if atoms.is_empty() {
        return None;
    }
    let (letters, end) = shown(word, formulas)?;
    let start = letters.first()?.time;
    let rows = atoms
        .iter()
        .map(|a| (a.to_string(), holds(a, &letters, end)))
        .collect();
    let (title, subtitle) = match word.cycle() {
        Some(cycle) => (
            format!("{title} (the word continues periodically)"),
            format!(
                "cycle from t = {} repeats every {}, shown to t = {end}; letter l drawn over [τ(l), τ(l+1)) (pointwise semantics)",
                cycle.letters()[0].time,
                cycle.period()
            ),
        ),
        None => (
            format!("{title} (finite word)"),
            "letter l drawn over [τ(l), τ(l+1)), the last one as an instant (pointwise semantics)".to_string(),
        ),
    };
    Some(Timeline {
        title,
        subtitle,
        rows,
        range: Some((start.to_f64(), end.to_f64())),
        windows: Vec::new(),
    })
}

/// The letters drawn, and the time the drawing ends: a finite word's last
/// letter, or the first letter of a lasso past the horizon. The report
/// page's word marks are these letters too.
fn shown(word: &TimedWord, formulas: &[&Formula]) -> Option<(Vec<Letter>, Time)> {
    let Some(cycle) = word.cycle() else {
        let end = word.prefix().last()?.time;
        return Some((word.prefix().to_vec(), end));
    };
    let start = cycle.letters().first()?.time.to_f64();
    let period = cycle.period().to_f64();
    let bound = formulas
        .iter()
        .map(|f| largest_bound(f))
        .fold(0.0, f64::max);
    let periods = ((bound - start) / period).ceil().max(PERIODS as f64);
    let wanted = word.prefix().len() as f64 + periods * cycle.letters().len() as f64;
    let mut letters = word.unroll(wanted.min(MAX_LETTERS as f64) as usize + 1)?;
    let end = letters.pop()?.time;
    Some((letters, end))
}

/// The largest finite bound of any interval of `f`: an upper bound, or the
/// lower one of an unbounded interval.
fn largest_bound(f: &Formula) -> f64 {
    let mut largest = 0.0_f64;
    let mut stack = vec![f];
    while let Some(g) = stack.pop() {
        if let Some(i) = g.interval() {
            let bound = match i.upper() {
                Upper::Finite { bound, .. } => bound,
                Upper::Infinite => i.lower(),
            };
            largest = largest.max(bound.to_f64());
        }
        stack.extend(g.children());
    }
    largest
}

/// The maximal intervals over which `atom` holds, letters held until the next one.
fn holds(atom: &str, letters: &[Letter], end: Time) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    for (i, letter) in letters.iter().enumerate() {
        if !letter.props.contains(atom) {
            continue;
        }
        let from = letter.time.to_f64();
        let until = letters.get(i + 1).map_or(end, |next| next.time).to_f64();
        match out.last_mut() {
            Some(last) if last.1 == from => last.1 = until,
            _ => out.push((from, until)),
        }
    }
    out
}

/// A timed word with the verdict of a formula on it.
#[derive(Clone, Debug, Serialize)]
pub struct Word {
    /// Whose word: a robot's name, or the word's.
    pub name: String,
    /// The formula, as written.
    pub formula: String,
    /// Its verdict on the word (`satisfied`, `violated`, `inconclusive`...).
    pub verdict: String,
    /// The letters shown, in time order: one mark each.
    pub letters: Vec<WordLetter>,
    /// The end of the shown span.
    pub end: f64,
    /// Letters past the first `MAX_LETTERS` were left out.
    pub truncated: bool,
}

/// One position of a timed word.
#[derive(Clone, Debug, Serialize)]
pub struct WordLetter {
    /// `τ(l)`.
    pub t: f64,
    /// `σ(l)`: the propositions that hold.
    pub props: Vec<String>,
}

impl Word {
    /// The letters of `word` that the timeline figure of `formula` shows
    /// (`shown`); `None` when it shows none.
    pub fn new(name: &str, word: &TimedWord, formula: &Formula, verdict: &str) -> Option<Word> {
        let (letters, end) = shown(word, &[formula])?;
        Some(Word {
            name: name.to_string(),
            formula: formula.to_string(),
            verdict: verdict.to_string(),
            letters: letters
                .iter()
                .take(MAX_LETTERS)
                .map(|l| WordLetter {
                    t: l.time.to_f64(),
                    props: l.props.iter().cloned().collect(),
                })
                .collect(),
            end: end.to_f64(),
            truncated: letters.len() > MAX_LETTERS,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Time {
        s.parse().expect("time")
    }

    #[test]
    fn lasso_is_unrolled_past_the_largest_bound() {
        // w2 of Example 5.1: red at 2.5 + 2.5 k.
        let word = TimedWord::lasso(
            vec![Letter::new(Vec::<String>::new(), t("0"))],
            vec![
                Letter::new(Vec::<String>::new(), t("2")),
                Letter::new(["red"], t("2.5")),
            ],
            t("2.5"),
        )
        .expect("word");
        let f = mitl::parse("G (red -> G[0,20] !red)").expect("formula");
        let timeline = word_timeline("phi", &word, &[&f]).expect("timeline");
        let (lo, hi) = timeline.range.expect("range");
        assert_eq!(lo, 0.0);
        assert!(hi >= 20.0, "{hi}");
        let red = &timeline.rows[0];
        assert_eq!(red.0, "red");
        assert_eq!(red.1[0], (2.5, 4.5));
        assert!(timeline.title.contains("continues periodically"));
    }

    #[test]
    fn finite_word_ends_in_an_instant_and_merges_runs() {
        let word = TimedWord::finite(vec![
            Letter::new(["a"], t("0")),
            Letter::new(["a"], t("1")),
            Letter::new(Vec::<String>::new(), t("2")),
            Letter::new(["a"], t("3")),
        ])
        .expect("word");
        let f = mitl::parse("F[0,1] a").expect("formula");
        let timeline = word_timeline("f", &word, &[&f]).expect("timeline");
        assert_eq!(timeline.rows[0].1, [(0.0, 2.0), (3.0, 3.0)]);
        assert_eq!(timeline.range, Some((0.0, 3.0)));
        assert!(word_timeline("f", &word, &[&mitl::parse("true").expect("formula")]).is_none());
    }
}

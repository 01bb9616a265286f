//! The collective timed word of a team (Defs. 5.2 and 5.3): the agents'
//! individual timed words merged on one time line.
//!
//! A collective position is an instant at which at least one agent reaches
//! a new state; agents that arrive at the same instant move together (one
//! position, as in the collective run of Example 5.1 at τ = 2.5), and every
//! other agent keeps its latest letter. The label is the union of the
//! agents' current letters (Def. 5.3).
//!
//! Lasso words compose into a lasso: after the latest cycle start `T0`, each
//! agent repeats with its own period, so the team repeats with the least
//! common multiple `L` of the periods; the collective cycle holds the
//! instants of `[T0, T0 + L)`. A finite word is known only up to its last
//! letter, so when any word is finite the collective word is finite and ends
//! at the earliest such last letter.

use std::collections::BTreeSet;

use num_integer::Integer;

use crate::time::{common_denominator, Time};
use crate::word::{Letter, TimedWord, WordError};

/// The most collective positions [`compose`] builds before giving up
/// ([`compose_within`] takes another limit).
pub const MAX_POSITIONS: usize = 10_000_000;

/// Why words do not compose.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CollectiveError {
    /// No word at all.
    #[error("a collective word needs at least one individual word")]
    NoWords,
    /// The words do not start at the same instant (Def. 5.2 starts every run together).
    #[error("word {index} starts at {time} but word 0 starts at {first}: individual runs start together")]
    StartMismatch {
        /// The 0-based index of the word.
        index: usize,
        /// Its first time.
        time: Time,
        /// The first time of word 0.
        first: Time,
    },
    /// The common period (or a time) does not fit exact arithmetic.
    #[error("the periods' least common multiple or the times overflow exact arithmetic")]
    Overflow,
    /// The collective word has too many positions.
    #[error("the collective word has more than {0} positions (the periods' least common multiple is too large)")]
    TooLong(usize),
    /// The result is not a timed word (cannot happen for valid inputs).
    #[error(transparent)]
    Word(#[from] WordError),
}

/// The collective timed word of `words` (Defs. 5.2-5.3; see the module docs).
///
/// # Errors
/// [`CollectiveError`] for no words, different start times, overflow or a
/// collective cycle above [`MAX_POSITIONS`] positions.
///
/// ```
/// use mitl::{collective::compose, Letter, TimedWord};
/// let t = |s: &str| s.parse().unwrap();
/// let a = TimedWord::lasso(vec![], vec![Letter::new(["p"], t("0"))], t("2")).unwrap();
/// let b = TimedWord::lasso(vec![], vec![Letter::new(["q"], t("0"))], t("3")).unwrap();
/// let g = compose(&[a, b]).unwrap();
/// assert_eq!(g.cycle().unwrap().period(), t("6"));
/// assert_eq!(g.cycle().unwrap().letters().len(), 4); // 0, 2, 3, 4
/// ```
pub fn compose(words: &[TimedWord]) -> Result<TimedWord, CollectiveError> {
    compose_within(words, MAX_POSITIONS)
}

/// [`compose`] with at most `max_positions` positions built, counted per
/// unrolled word and for the merged word before it is built.
///
/// # Errors
/// As [`compose`], with [`CollectiveError::TooLong`] naming `max_positions`.
pub fn compose_within(
    words: &[TimedWord],
    max_positions: usize,
) -> Result<TimedWord, CollectiveError> {
    let first = words.first().ok_or(CollectiveError::NoWords)?.start_time();
    for (index, w) in words.iter().enumerate() {
        let time = w.start_time();
        if time != first {
            return Err(CollectiveError::StartMismatch { index, time, first });
        }
    }
    match horizon(words)? {
        Horizon::Finite(end) => {
            let letters = merge(words, &end, true, max_positions)?;
            Ok(TimedWord::finite(letters)?)
        }
        Horizon::Lasso { start, period } => {
            let end = start
                .checked_add(&period)
                .ok_or(CollectiveError::Overflow)?;
            let mut prefix = merge(words, &end, false, max_positions)?;
            let at = prefix.partition_point(|l| l.time < start);
            let cycle = prefix.split_off(at);
            Ok(TimedWord::lasso(prefix, cycle, period)?)
        }
    }
}

/// How far the collective word is built.
enum Horizon {
    /// Up to and including this time.
    Finite(Time),
    /// A cycle from `start` with `period`.
    Lasso { start: Time, period: Time },
}

fn horizon(words: &[TimedWord]) -> Result<Horizon, CollectiveError> {
    let finite_end = words
        .iter()
        .filter(|w| w.is_finite())
        .filter_map(|w| w.prefix().last().map(|l| l.time))
        .min();
    if let Some(end) = finite_end {
        return Ok(Horizon::Finite(end));
    }
    let cycles: Vec<_> = words.iter().filter_map(|w| w.cycle()).collect();
    let start = cycles
        .iter()
        .filter_map(|c| c.letters().first().map(|l| l.time))
        .max()
        .unwrap_or(Time::ZERO);
    let periods: Vec<Time> = cycles.iter().map(|c| c.period()).collect();
    let denom = common_denominator(&periods).ok_or(CollectiveError::Overflow)?;
    let mut lcm: i128 = 1;
    for p in &periods {
        let ticks = p.to_ticks(denom).ok_or(CollectiveError::Overflow)?;
        lcm = (lcm / lcm.gcd(&ticks))
            .checked_mul(ticks)
            .ok_or(CollectiveError::Overflow)?;
    }
    let lcm = u64::try_from(lcm).map_err(|_| CollectiveError::Overflow)?;
    let period = Time::from_ticks(lcm, denom).ok_or(CollectiveError::Overflow)?;
    Ok(Horizon::Lasso { start, period })
}

/// The collective letters at every instant before `end` (or up to it when
/// `inclusive`), each agent contributing its latest letter.
fn merge(
    words: &[TimedWord],
    end: &Time,
    inclusive: bool,
    max_positions: usize,
) -> Result<Vec<Letter>, CollectiveError> {
    let before = |t: &Time| if inclusive { t <= end } else { t < end };
    let streams: Vec<Vec<Letter>> = words
        .iter()
        .map(|w| letters_while(w, &before, max_positions))
        .collect::<Result<_, _>>()?;
    let mut instants: Vec<Time> = streams.iter().flatten().map(|l| l.time).collect();
    instants.sort();
    instants.dedup();
    if instants.len() > max_positions {
        return Err(CollectiveError::TooLong(max_positions));
    }
    let mut next = vec![0usize; streams.len()];
    let mut out = Vec::with_capacity(instants.len());
    for time in instants {
        let mut props = BTreeSet::new();
        for (stream, k) in streams.iter().zip(next.iter_mut()) {
            while *k + 1 < stream.len() && stream[*k + 1].time <= time {
                *k += 1;
            }
            props.extend(stream[*k].props.iter().cloned());
        }
        out.push(Letter { props, time });
    }
    Ok(out)
}

/// The letters of `word` while `keep` holds of their times (unrolling a lasso).
fn letters_while(
    word: &TimedWord,
    keep: &dyn Fn(&Time) -> bool,
    max_positions: usize,
) -> Result<Vec<Letter>, CollectiveError> {
    let mut out: Vec<Letter> = word
        .prefix()
        .iter()
        .take_while(|l| keep(&l.time))
        .cloned()
        .collect();
    let Some(cycle) = word.cycle() else {
        return Ok(out);
    };
    let mut shift = Time::ZERO;
    loop {
        for letter in cycle.letters() {
            let time = letter
                .time
                .checked_add(&shift)
                .ok_or(CollectiveError::Overflow)?;
            if !keep(&time) {
                return Ok(out);
            }
            if out.len() >= max_positions {
                return Err(CollectiveError::TooLong(max_positions));
            }
            out.push(Letter {
                props: letter.props.clone(),
                time,
            });
        }
        shift = shift
            .checked_add(&cycle.period())
            .ok_or(CollectiveError::Overflow)?;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Time {
        s.parse().expect("time")
    }

    fn l(props: &[&str], time: &str) -> Letter {
        Letter::new(props.iter().copied(), t(time))
    }

    /// Example 5.1: the individual runs of the two agents and the collective
    /// word the thesis gives for them, up to τ = 5.
    #[test]
    fn example_5_1_collective_word() {
        let w1 = TimedWord::finite(vec![
            l(&["green"], "0"),
            l(&[], "1"),
            l(&[], "2.5"),
            l(&[], "3"),
            l(&["green"], "5"),
        ])
        .expect("word 1");
        let w2 = TimedWord::finite(vec![
            l(&[], "0"),
            l(&[], "2"),
            l(&["red"], "2.5"),
            l(&[], "4.5"),
            l(&["red"], "5"),
        ])
        .expect("word 2");
        let g = compose(&[w1, w2]).expect("composes");
        let expected = vec![
            l(&["green"], "0"),
            l(&[], "1"),
            l(&[], "2"),
            l(&["red"], "2.5"),
            l(&["red"], "3"),
            l(&[], "4.5"),
            l(&["green", "red"], "5"),
        ];
        assert_eq!(g.prefix(), expected.as_slice());
        assert!(g.is_finite());
    }

    #[test]
    fn lassos_compose_with_the_least_common_period() {
        let a = TimedWord::lasso(vec![l(&["a0"], "0")], vec![l(&["a"], "1")], t("1")).expect("a");
        let b = TimedWord::lasso(vec![], vec![l(&["b"], "0"), l(&[], "1/2")], t("3/2")).expect("b");
        let g = compose(&[a, b]).expect("composes");
        let cycle = g.cycle().expect("lasso");
        assert_eq!(cycle.period(), t("3"));
        let times: Vec<String> = cycle.letters().iter().map(|l| l.time.to_string()).collect();
        assert_eq!(times, ["1", "1.5", "2", "3", "3.5"]);
        assert_eq!(g.prefix(), &[l(&["a0", "b"], "0"), l(&["a0"], "1/2")]);
        assert_eq!(cycle.letters()[0].props, BTreeSet::from(["a".to_string()]));
    }

    #[test]
    fn mismatched_starts_are_refused() {
        let a = TimedWord::finite(vec![l(&[], "0")]).expect("a");
        let b = TimedWord::finite(vec![l(&[], "1")]).expect("b");
        assert!(matches!(
            compose(&[a, b]),
            Err(CollectiveError::StartMismatch { index: 1, .. })
        ));
        assert_eq!(compose(&[]), Err(CollectiveError::NoWords));
    }

    /// The limit counts positions before they are built: the 7 letters of
    /// the composed word above pass at 7 and are refused at 6.
    #[test]
    fn the_position_limit_is_the_callers() {
        let a = TimedWord::lasso(vec![l(&["a0"], "0")], vec![l(&["a"], "1")], t("1")).expect("a");
        let b = TimedWord::lasso(vec![], vec![l(&["b"], "0"), l(&[], "1/2")], t("3/2")).expect("b");
        let words = [a, b];
        assert!(compose_within(&words, 7).is_ok());
        assert_eq!(compose_within(&words, 6), Err(CollectiveError::TooLong(6)));
    }
}

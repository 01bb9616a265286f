//! Timed words (Def. 2.10): finite ones, for traces, and infinite ones given as lassos.

use std::collections::BTreeSet;
use std::fmt;

use crate::time::Time;

/// One position of a timed word: the propositions that hold, and when.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Letter {
    /// `w(l)`: the atomic propositions true at this position.
    #[cfg_attr(feature = "serde", serde(default))]
    pub props: BTreeSet<String>,
    /// `τ(l)`.
    pub time: Time,
}

impl Letter {
    /// A letter with the given propositions at time `time`.
    pub fn new<S: Into<String>>(props: impl IntoIterator<Item = S>, time: Time) -> Letter {
        Letter {
            props: props.into_iter().map(Into::into).collect(),
            time,
        }
    }
}

/// The repeating part of a lasso word.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Cycle {
    letters: Vec<Letter>,
    period: Time,
}

impl Cycle {
    /// The letters of the first repetition, with their absolute times.
    pub fn letters(&self) -> &[Letter] {
        &self.letters
    }

    /// The time shift between two repetitions.
    pub fn period(&self) -> Time {
        self.period
    }
}

/// Where a word is malformed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Part {
    /// The finite prefix.
    Prefix,
    /// The cycle.
    Cycle,
}

impl fmt::Display for Part {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Part::Prefix => "prefix",
            Part::Cycle => "cycle",
        })
    }
}

/// Why a sequence of letters is not a timed word.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum WordError {
    /// A word without any letter.
    #[error("a timed word needs at least one letter")]
    Empty,
    /// A lasso whose cycle has no letter.
    #[error("the cycle of a lasso word needs at least one letter")]
    EmptyCycle,
    /// A lasso whose period is zero.
    #[error("the period of a lasso word must be positive")]
    ZeroPeriod,
    /// Time does not strictly increase (Def. 2.9, monotonicity).
    #[error("{part} letter {index}: time {time} is not after the previous time {previous} (time must strictly increase)")]
    NotIncreasing {
        /// Prefix or cycle.
        part: Part,
        /// 0-based index in that part.
        index: usize,
        /// Its time.
        time: Time,
        /// The time before it.
        previous: Time,
    },
    /// The last cycle letter is not before the first one of the next repetition.
    #[error("the cycle spans {span} but its period is only {period}: the last letter must come before the first letter of the next repetition")]
    PeriodTooShort {
        /// Last minus first cycle time.
        span: Time,
        /// The period.
        period: Time,
    },
    /// Times too large to compute with exactly.
    #[error("the times of the word are too large to compute with exactly")]
    Overflow,
}

/// A timed word `(w(0), τ(0))(w(1), τ(1))…` (Def. 2.10).
///
/// Either finite (a trace), or infinite as a lasso: a prefix followed by a
/// cycle repeated forever, repetition `j` shifted by `j` periods. A lasso meets
/// Def. 2.9: time strictly increases and, the period being positive, progresses.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TimedWord {
    prefix: Vec<Letter>,
    cycle: Option<Cycle>,
}

impl TimedWord {
    /// A finite word; time must strictly increase.
    pub fn finite(letters: Vec<Letter>) -> Result<TimedWord, WordError> {
        if letters.is_empty() {
            return Err(WordError::Empty);
        }
        check_increasing(&letters, Part::Prefix, None)?;
        Ok(TimedWord {
            prefix: letters,
            cycle: None,
        })
    }

    /// The infinite word `prefix · cycle · (cycle + period) · (cycle + 2·period) · …`.
    ///
    /// `cycle` holds the letters of the first repetition with absolute times.
    pub fn lasso(
        prefix: Vec<Letter>,
        cycle: Vec<Letter>,
        period: Time,
    ) -> Result<TimedWord, WordError> {
        let (first, last) = match (cycle.first(), cycle.last()) {
            (Some(f), Some(l)) => (f.time, l.time),
            _ => return Err(WordError::EmptyCycle),
        };
        if period.is_zero() {
            return Err(WordError::ZeroPeriod);
        }
        check_increasing(&prefix, Part::Prefix, None)?;
        check_increasing(&cycle, Part::Cycle, prefix.last().map(|l| l.time))?;
        let span = last.checked_sub(&first).ok_or(WordError::Overflow)?;
        if span >= period {
            return Err(WordError::PeriodTooShort { span, period });
        }
        Ok(TimedWord {
            prefix,
            cycle: Some(Cycle {
                letters: cycle,
                period,
            }),
        })
    }

    /// The finite prefix (the whole word when finite).
    pub fn prefix(&self) -> &[Letter] {
        &self.prefix
    }

    /// The cycle of a lasso word, `None` for a finite word.
    pub fn cycle(&self) -> Option<&Cycle> {
        self.cycle.as_ref()
    }

    /// The time of the first letter.
    pub fn start_time(&self) -> Time {
        self.prefix
            .first()
            .or_else(|| self.cycle.as_ref().and_then(|c| c.letters.first()))
            .map_or(Time::ZERO, |l| l.time)
    }

    /// Whether the word is finite.
    pub fn is_finite(&self) -> bool {
        self.cycle.is_none()
    }

    /// The letters of the first `n` positions (unrolling the cycle as needed;
    /// fewer when the word is finite and shorter). `None` on time overflow.
    pub fn unroll(&self, n: usize) -> Option<Vec<Letter>> {
        let mut out: Vec<Letter> = self.prefix.iter().take(n).cloned().collect();
        let Some(cycle) = &self.cycle else {
            return Some(out);
        };
        let mut shift = Time::ZERO;
        while out.len() < n {
            for letter in cycle.letters.iter().take(n - out.len()) {
                out.push(Letter {
                    props: letter.props.clone(),
                    time: letter.time.checked_add(&shift)?,
                });
            }
            shift = shift.checked_add(&cycle.period)?;
        }
        Some(out)
    }
}

fn check_increasing(letters: &[Letter], part: Part, before: Option<Time>) -> Result<(), WordError> {
    let mut previous = before;
    for (index, letter) in letters.iter().enumerate() {
        if let Some(p) = previous {
            if letter.time <= p {
                return Err(WordError::NotIncreasing {
                    part,
                    index,
                    time: letter.time,
                    previous: p,
                });
            }
        }
        previous = Some(letter.time);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn l(props: &[&str], time: &str) -> Letter {
        Letter::new(props.iter().copied(), time.parse().expect("time"))
    }

    #[test]
    fn lasso_unrolls_with_period_shift() {
        let w = TimedWord::lasso(
            vec![l(&["a"], "0")],
            vec![l(&[], "1"), l(&["b"], "2")],
            Time::from_integer(1),
        );
        assert!(matches!(w, Err(WordError::PeriodTooShort { .. })));
        let w = TimedWord::lasso(
            vec![l(&["a"], "0")],
            vec![l(&[], "1"), l(&["b"], "2")],
            "3".parse().expect("time"),
        )
        .expect("valid");
        let u = w.unroll(5).expect("small");
        let times: Vec<String> = u.iter().map(|x| x.time.to_string()).collect();
        assert_eq!(times, ["0", "1", "2", "4", "5"]);
    }

    #[test]
    fn rejects_non_increasing_time() {
        let e = TimedWord::finite(vec![l(&[], "0"), l(&[], "0")]).expect_err("equal times");
        assert_eq!(
            e.to_string(),
            "prefix letter 1: time 0 is not after the previous time 0 (time must strictly increase)"
        );
        let e = TimedWord::lasso(vec![l(&[], "2")], vec![l(&[], "1")], Time::from_integer(1))
            .expect_err("cycle before prefix");
        assert!(matches!(
            e,
            WordError::NotIncreasing {
                part: Part::Cycle,
                index: 0,
                ..
            }
        ));
    }
}

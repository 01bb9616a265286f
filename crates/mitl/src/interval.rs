//! Non-punctual timing intervals of MITL operators (Section 2.6: `I = [a, b]`, `a < b`).

use std::fmt;

use crate::time::Time;

/// The upper end of an interval.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Upper {
    /// A finite bound `b`, included when `closed`.
    Finite {
        /// The bound.
        bound: Time,
        /// Whether `b` itself belongs to the interval (`]` rather than `)`).
        closed: bool,
    },
    /// No upper bound (`inf)`).
    Infinite,
}

/// Why an interval is not a legal MITL interval.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IntervalError {
    /// `a = b`: MITL forbids punctual intervals.
    #[error("the interval {0} is punctual: MITL requires a < b")]
    Punctual(String),
    /// `a > b`.
    #[error("the interval {0} is empty: its lower bound exceeds its upper bound")]
    Empty(String),
}

/// An interval `⟨a, b⟩` of non-negative rationals with `a < b`.
///
/// The invariant `a < b` holds for every value of this type: it is checked by
/// [`Interval::new`], the only constructor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Interval {
    lower: Time,
    lower_closed: bool,
    upper: Upper,
}

impl Interval {
    /// `[0, ∞)`, the interval of an operator written without one.
    pub const UNBOUNDED: Interval = Interval {
        lower: Time::ZERO,
        lower_closed: true,
        upper: Upper::Infinite,
    };

    /// The interval with the given ends; rejects punctual and empty ones.
    pub fn new(lower: Time, lower_closed: bool, upper: Upper) -> Result<Interval, IntervalError> {
        let interval = Interval {
            lower,
            lower_closed,
            upper,
        };
        match upper {
            Upper::Finite { bound, .. } if bound == lower => {
                Err(IntervalError::Punctual(interval.to_string()))
            }
            Upper::Finite { bound, .. } if bound < lower => {
                Err(IntervalError::Empty(interval.to_string()))
            }
            _ => Ok(interval),
        }
    }

    /// The lower bound `a`.
    pub fn lower(&self) -> Time {
        self.lower
    }

    /// Whether `a` belongs to the interval.
    pub fn lower_closed(&self) -> bool {
        self.lower_closed
    }

    /// The upper end.
    pub fn upper(&self) -> Upper {
        self.upper
    }

    /// Whether this is `[0, ∞)`.
    pub fn is_unbounded(&self) -> bool {
        *self == Interval::UNBOUNDED
    }

    /// Whether `d` lies in the interval.
    pub fn contains(&self, d: Time) -> bool {
        let above = if self.lower_closed {
            d >= self.lower
        } else {
            d > self.lower
        };
        let below = match self.upper {
            Upper::Finite {
                bound,
                closed: true,
            } => d <= bound,
            Upper::Finite {
                bound,
                closed: false,
            } => d < bound,
            Upper::Infinite => true,
        };
        above && below
    }
}

impl fmt::Display for Interval {
    /// `[a,b]`, `(a,b]`, `[a,b)`, `(a,b)` or `[a,inf)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let open = if self.lower_closed { '[' } else { '(' };
        match self.upper {
            Upper::Finite { bound, closed } => {
                let close = if closed { ']' } else { ')' };
                write!(f, "{open}{},{bound}{close}", self.lower)
            }
            Upper::Infinite => write!(f, "{open}{},inf)", self.lower),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(s: &str) -> Time {
        s.parse().expect("valid time")
    }

    #[test]
    fn rejects_punctual_and_empty() {
        let p = Interval::new(
            t("2"),
            true,
            Upper::Finite {
                bound: t("2"),
                closed: true,
            },
        );
        assert!(matches!(p, Err(IntervalError::Punctual(_))));
        let e = Interval::new(
            t("3"),
            true,
            Upper::Finite {
                bound: t("2"),
                closed: true,
            },
        );
        assert!(matches!(e, Err(IntervalError::Empty(_))));
    }

    #[test]
    fn membership_respects_closedness() {
        let i = Interval::new(
            t("2"),
            false,
            Upper::Finite {
                bound: t("5"),
                closed: true,
            },
        )
        .expect("legal");
        assert!(!i.contains(t("2")));
        assert!(i.contains(t("2.0001")));
        assert!(i.contains(t("5")));
        assert!(!i.contains(t("5.0001")));
        assert_eq!(i.to_string(), "(2,5]");
        assert!(Interval::UNBOUNDED.contains(t("1000000")));
    }
}

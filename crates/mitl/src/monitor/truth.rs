//! Kleene's strong three-valued logic, the truth values of the monitor.
//!
//! On a lasso word every value is [`Truth::True`] or [`Truth::False`]
//! (Def. 2.14 decides every position). On a finite word a value may be
//! [`Truth::Unknown`]: some continuations of the word satisfy the subformula
//! there and others may not. The order `False < Unknown < True` makes `∧` the
//! minimum and `∨` the maximum; `¬` swaps `True` and `False`.

/// A truth value of Kleene's logic, ordered `False < Unknown < True`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Truth {
    /// Fails on every continuation.
    False,
    /// Not decided by the observed letters.
    Unknown,
    /// Holds on every continuation.
    True,
}

impl Truth {
    /// The definite value of a boolean.
    pub(crate) fn from_bool(b: bool) -> Truth {
        if b {
            Truth::True
        } else {
            Truth::False
        }
    }

    /// `¬self`.
    pub(crate) fn not(self) -> Truth {
        match self {
            Truth::False => Truth::True,
            Truth::Unknown => Truth::Unknown,
            Truth::True => Truth::False,
        }
    }

    /// `self ∧ other`: the minimum.
    pub(crate) fn and(self, other: Truth) -> Truth {
        self.min(other)
    }

    /// `self ∨ other`: the maximum.
    pub(crate) fn or(self, other: Truth) -> Truth {
        self.max(other)
    }

    /// `self ↔ other` = `(self → other) ∧ (other → self)`: unknown as soon as
    /// either side is.
    pub(crate) fn iff(self, other: Truth) -> Truth {
        if self == Truth::Unknown || other == Truth::Unknown {
            Truth::Unknown
        } else {
            Truth::from_bool(self == other)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Truth::{self, False, True, Unknown};

    const ALL: [Truth; 3] = [False, Unknown, True];

    #[test]
    fn iff_is_the_conjunction_of_both_implications() {
        for a in ALL {
            for b in ALL {
                let expected = a.not().or(b).and(b.not().or(a));
                assert_eq!(a.iff(b), expected, "{a:?} <-> {b:?}");
            }
        }
    }

    #[test]
    fn de_morgan_and_involution_hold() {
        for a in ALL {
            assert_eq!(a.not().not(), a);
            for b in ALL {
                assert_eq!(a.and(b).not(), a.not().or(b.not()));
            }
        }
    }
}

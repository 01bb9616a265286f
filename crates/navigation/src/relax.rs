//! `relaxBounds(φ_i, max_i)` of Algorithm 3 (line 16): every time
//! interval `[a, b]` of the formula, `0 ≤ a < b`, becomes `[a, b + max_i]`
//! (the extracted text reads "`a > b ≥ 0`", a garble; see
//! `docs/navigation.md`).
//!
//! Exactly as the thesis states it, on every temporal operator:
//! * a finite upper bound `b` becomes `b + max`, its closedness kept
//!   (`[a, b)` becomes `[a, b + max)`), the lower end untouched;
//! * an unbounded interval `[a, ∞)` stays as it is (no bound to relax);
//! * punctual intervals `[a, a]` do not exist in MITL (Marmot's
//!   [`mitl::Interval`] refuses them), so there is no case to handle.
//!
//! Relaxing a deadline weakens `◇` and `U` where they occur positively
//! (the relaxed formula is implied by the original), but it *strengthens*
//! `□` and `R` (a safety window of `[0, 120]` becomes `[0, 120 + max]`)
//! and anything under a negation. The thesis relaxes them all; so does
//! Marmot, and the docs say so.

use mitl::{Formula, Interval, Time, Upper};

use crate::error::NavError;

/// `φ` with every finite upper bound `b` raised to `b + max`.
///
/// `O(|φ|)`.
///
/// # Errors
/// [`NavError::Plan`] (naming no robot: `"relaxBounds"`) when `b + max`
/// overflows exact arithmetic.
pub fn relax_bounds(formula: &Formula, max: Time) -> Result<Formula, NavError> {
    let go = |f: &Formula| relax_bounds(f, max).map(Box::new);
    let i = |iv: &Interval| relax_interval(*iv, max);
    Ok(match formula {
        Formula::True | Formula::False | Formula::Atom(_) => formula.clone(),
        Formula::Not(f) => Formula::Not(go(f)?),
        Formula::And(a, b) => Formula::And(go(a)?, go(b)?),
        Formula::Or(a, b) => Formula::Or(go(a)?, go(b)?),
        Formula::Implies(a, b) => Formula::Implies(go(a)?, go(b)?),
        Formula::Iff(a, b) => Formula::Iff(go(a)?, go(b)?),
        Formula::Eventually(iv, f) => Formula::Eventually(i(iv)?, go(f)?),
        Formula::Always(iv, f) => Formula::Always(i(iv)?, go(f)?),
        Formula::Until(iv, a, b) => Formula::Until(i(iv)?, go(a)?, go(b)?),
        Formula::Release(iv, a, b) => Formula::Release(i(iv)?, go(a)?, go(b)?),
    })
}

/// `⟨a, b⟩ ↦ ⟨a, b + max⟩`; `⟨a, ∞)` unchanged.
///
/// # Errors
/// As [`relax_bounds`].
pub fn relax_interval(interval: Interval, max: Time) -> Result<Interval, NavError> {
    let overflow = || NavError::Plan {
        robot: "relaxBounds".into(),
        what: format!("{interval} relaxed by {max} overflows exact arithmetic"),
    };
    match interval.upper() {
        Upper::Infinite => Ok(interval),
        Upper::Finite { bound, closed } => {
            let bound = bound.checked_add(&max).ok_or_else(overflow)?;
            // b + max ≥ b > a: never punctual nor empty.
            Interval::new(
                interval.lower(),
                interval.lower_closed(),
                Upper::Finite { bound, closed },
            )
            .map_err(|_| overflow())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn relaxed(src: &str, max: &str) -> String {
        let f = mitl::parse(src).expect("formula");
        relax_bounds(&f, max.parse().expect("time"))
            .expect("relaxed")
            .to_string()
    }

    #[test]
    fn the_thesis_tasks() {
        assert_eq!(
            relaxed(
                "G[0,120] !obs && F[10,25] mission13 && F[30,45] mission11",
                "4"
            ),
            "G[0,124] !obs && F[10,29] mission13 && F[30,49] mission11"
        );
    }

    #[test]
    fn open_ends_unbounded_and_nested() {
        assert_eq!(relaxed("F(1,2) p", "1/2"), "F(1,2.5) p");
        assert_eq!(relaxed("F[3,inf) p", "7"), "F[3,inf) p");
        assert_eq!(relaxed("G F p", "7"), "G F p");
        assert_eq!(
            relaxed("p U[0,5] (q R[1,2] !F[0,1] r)", "1"),
            "p U[0,6] q R[1,3] !F[0,2] r"
        );
        assert_eq!(relaxed("F[10,25] p", "0"), "F[10,25] p");
    }

    #[test]
    fn relaxed_eventually_is_implied() {
        // A deadline met late by at most max is met by the relaxed formula.
        use mitl::{Letter, Monitor, Semantics, TimedWord, Verdict};
        let f = mitl::parse("F[10,25] p").expect("f");
        let late = TimedWord::finite(vec![
            Letter::new(Vec::<String>::new(), Time::ZERO),
            Letter::new(["p"], Time::from_integer(28)),
        ])
        .expect("word");
        let m = |f: &Formula| Monitor::new(f, Semantics::Weak).check(&late);
        assert_eq!(m(&f), Ok(Verdict::Violated));
        let g = relax_bounds(&f, Time::from_integer(3)).expect("g");
        assert_eq!(m(&g), Ok(Verdict::Satisfied));
    }
}

//! The timed until `φ₁ U_I φ₂` of Def. 2.14 at every stored position, once
//! for lasso and finite words alike (generic over [`Trace`]).
//!
//! At position `l`, with `start = l` (weak) or `l + 1` (strict):
//!
//! * `l_?` = first index `≥ start` where `φ₁` is not true, `l_F` = first
//!   index `≥ start` where `φ₁` is false (either may not exist: `∞`);
//! * the window of `I` is an index range `[lo, hi]` because time increases:
//!   `lo` = first index with `τ − τ(l) ≥ a` (`> a` if open), `hi` = last index
//!   with `τ − τ(l) ≤ b` (`< b` if open), `∞` when `I` is unbounded;
//! * the value is **true** if `φ₂` is true at some index of
//!   `[max(start, lo), min(l_?, hi)]` (`φ₁` is true strictly before it);
//!   else **unknown** if `φ₂` is not false at some index of
//!   `[max(start, lo), min(l_F, hi)]`, or if `φ₁` is never false from `start`
//!   on and an unobserved letter could lie in the window (finite words only:
//!   `b = ∞` or `τ(l) + b > τ(n−1)`); else **false**.
//!
//! On a lasso all values are definite, `l_? = l_F`, and the rule is exactly
//! Def. 2.14: a witness `l'` needs `φ₂` at `l'`, `τ(l') − τ(l) ∈ I`, and `φ₁`
//! on `[start, l')`, i.e. `l' ≤ l_F`. On a finite word it is sound (a definite
//! value holds on every continuation): see [`super::check`].
//!
//! Complexity: `O((m + k)·log(m + k))` per until over `m + k` stored slots
//! (each window end is a gallop in the prefix or repetition arithmetic plus a
//! binary search in the cycle; the rest is `O(1)` per slot with prefix sums).

use super::trace::{Count, Index, Trace, Window};
use super::truth::Truth;
use super::MonitorError;
use crate::semantics::Semantics;

fn checked(x: Option<i128>) -> Result<i128, MonitorError> {
    x.ok_or(MonitorError::Overflow)
}

fn min_upper(a: Option<Index>, b: Option<Index>) -> Option<Index> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, None) => a,
        (None, b) => b,
    }
}

/// The values of `φ₁ U_I φ₂` at the first `upto` slots of `trace`, given
/// those of `φ₁` (`lhs`) and `φ₂` (`rhs`) on at least the first
/// [`Trace::reach`]`(upto, sup I)` slots.
pub(crate) fn until<T: Trace>(
    trace: &T,
    window: Window,
    semantics: Semantics,
    lhs: &[Truth],
    rhs: &[Truth],
    upto: usize,
) -> Result<Vec<Truth>, MonitorError> {
    let definite = !lhs.iter().chain(rhs).any(|&v| v == Truth::Unknown);
    let lhs_not_true: Vec<bool> = lhs.iter().map(|&v| v != Truth::True).collect();
    let not_true = trace.next_table(&lhs_not_true);
    let rhs_true = Count::new(rhs.iter().map(|&v| v == Truth::True));
    let (false_at, rhs_possible) = if definite {
        (None, None)
    } else {
        let lhs_false: Vec<bool> = lhs.iter().map(|&v| v == Truth::False).collect();
        (
            Some(trace.next_table(&lhs_false)),
            Some(Count::new(rhs.iter().map(|&v| v != Truth::False))),
        )
    };
    let offset = Index::from(semantics == Semantics::Strict);
    let mut out = Vec::with_capacity(upto);
    for slot in 0..upto.min(trace.slots()) {
        let l = slot as Index;
        let tau = trace.tick(slot);
        let start = l + offset;
        let first = trace.first_at_or_after(l, checked(tau.checked_add(window.first))?)?;
        let last = match window.last {
            None => None,
            Some(b) => Some(trace.last_at_or_before(l, checked(tau.checked_add(b))?)?),
        };
        let l_unknown = trace.next_hit(&not_true, start)?;
        let witnessed = match first {
            Some(lo) => trace.any(&rhs_true, lo.max(start), min_upper(l_unknown, last))?,
            None => false,
        };
        let value = if witnessed {
            Truth::True
        } else {
            // With definite operands `l_F = l_?` and "not false" is "true".
            let (l_false, possible) = match (&false_at, &rhs_possible, first) {
                (Some(table), Some(count), Some(lo)) => {
                    let l_false = trace.next_hit(table, start)?;
                    let possible = trace.any(count, lo.max(start), min_upper(l_false, last))?;
                    (l_false, possible)
                }
                (Some(table), _, _) => (trace.next_hit(table, start)?, false),
                _ => (l_unknown, false),
            };
            let sup = match window.sup {
                None => None,
                Some(b) => Some(checked(tau.checked_add(b))?),
            };
            if possible || (l_false.is_none() && trace.unobserved_before(sup)) {
                Truth::Unknown
            } else {
                Truth::False
            }
        };
        out.push(value);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::interval::{Interval, Upper};
    use crate::monitor::fixtures::{lasso_word, letters};
    use crate::monitor::trace::{FiniteTrace, LassoTrace, Scale};
    use crate::time::Time;

    /// Prefix at 0, 1; cycle at 3, 4 with period 2: times 0 1 3 4 5 6 7 8 …
    fn lasso() -> LassoTrace {
        let w = lasso_word();
        LassoTrace::new(w.prefix(), w.cycle().expect("lasso"), Scale::new(1)).expect("small")
    }

    fn time_of(i: usize) -> i128 {
        [0, 1, 3, 4][i.min(2 + (i - i.min(2)) % 2)] + 2 * (i.saturating_sub(2) / 2) as i128
    }

    fn slot_of(i: usize) -> usize {
        if i < 2 {
            i
        } else {
            2 + (i - 2) % 2
        }
    }

    fn interval(a: u64, a_closed: bool, b: Option<(u64, bool)>) -> Interval {
        let upper = match b {
            Some((b, closed)) => Upper::Finite {
                bound: Time::from_integer(b),
                closed,
            },
            None => Upper::Infinite,
        };
        Interval::new(Time::from_integer(a), a_closed, upper).expect("legal")
    }

    /// Def. 2.14 on the unrolled lasso, far enough (times grow by 1 per
    /// index at least, and every pattern repeats within 4 indices).
    fn brute(i: &Interval, strict: bool, lhs: &[bool], rhs: &[bool], l: usize) -> bool {
        let start = l + usize::from(strict);
        (start..start + 40).any(|lp| {
            let d = Time::from_integer(u64::try_from(time_of(lp) - time_of(l)).expect("later"));
            i.contains(d) && rhs[slot_of(lp)] && (start..lp).all(|x| lhs[slot_of(x)])
        })
    }

    #[test]
    fn time_of_fixture() {
        let got: Vec<i128> = (0..8).map(time_of).collect();
        assert_eq!(got, [0, 1, 3, 4, 5, 6, 7, 8]);
    }

    /// Every φ₁/φ₂ pattern over the 4 slots, windows with open and closed
    /// ends that straddle the prefix/cycle boundary and span repetitions, and
    /// both semantics: the first false φ₁ wraps around the cycle.
    #[test]
    fn lasso_until_matches_def_2_14_on_every_pattern() {
        let tr = lasso();
        let windows = [
            interval(0, true, None),
            interval(2, false, None),
            interval(0, true, Some((1, true))),
            interval(0, true, Some((1, false))),
            interval(1, false, Some((3, true))),
            interval(2, true, Some((3, false))),
            interval(3, false, Some((9, true))),
            interval(7, true, Some((8, true))),
        ];
        for bits in 0..256u32 {
            let lhs: Vec<bool> = (0..4).map(|i| bits & (1 << i) != 0).collect();
            let rhs: Vec<bool> = (4..8).map(|i| bits & (1 << i) != 0).collect();
            let tv = |v: &[bool]| v.iter().map(|&b| Truth::from_bool(b)).collect::<Vec<_>>();
            for i in &windows {
                for (strict, semantics) in [(false, Semantics::Weak), (true, Semantics::Strict)] {
                    let window = Scale::new(1).window(i).expect("small");
                    let got =
                        until(&tr, window, semantics, &tv(&lhs), &tv(&rhs), 4).expect("small");
                    let want: Vec<Truth> = (0..4)
                        .map(|l| Truth::from_bool(brute(i, strict, &lhs, &rhs, l)))
                        .collect();
                    assert_eq!(got, want, "{i} {semantics} lhs {lhs:?} rhs {rhs:?}");
                }
            }
        }
    }

    #[test]
    fn finite_until_is_unknown_only_when_a_continuation_could_decide() {
        let w = letters(&["0", "1", "3"]);
        let tr = FiniteTrace::new(&w, Scale::new(1)).expect("small");
        let (f, u, tt) = (Truth::False, Truth::Unknown, Truth::True);
        let run = |i: Interval, lhs: &[Truth], rhs: &[Truth]| {
            let window = Scale::new(1).window(&i).expect("small");
            until(&tr, window, Semantics::Weak, lhs, rhs, 3).expect("small")
        };
        // ψ nowhere, φ everywhere: unknown while the window reaches past 3.
        let g = run(interval(0, true, Some((3, true))), &[tt; 3], &[f; 3]);
        assert_eq!(g, [f, u, u]);
        // From 1, delays in (2, 3) of [0,3) reach past time 3 (a letter at 3.5
        // could be a witness), from 0 they do not.
        let g = run(interval(0, true, Some((3, false))), &[tt; 3], &[f; 3]);
        assert_eq!(g, [f, u, u]);
        // ψ at time 3: inside [0,3] from 0, outside [0,3), and nothing can
        // come between 3 and 3.
        let g = run(interval(0, true, Some((3, true))), &[tt; 3], &[f, f, tt]);
        assert_eq!(g, [tt, tt, tt]);
        let g = run(interval(0, true, Some((3, false))), &[tt; 3], &[f, f, tt]);
        assert_eq!(g, [f, tt, tt]);
        // φ false at slot 1 blocks every later witness, observed or not.
        let g = run(interval(0, true, None), &[tt, f, tt], &[f; 3]);
        assert_eq!(g, [f, f, u]);
        // ψ unknown in the window, before φ's first false.
        let g = run(interval(0, true, Some((1, true))), &[u, f, tt], &[f, u, f]);
        assert_eq!(g, [u, u, u]);
        let g = run(interval(0, true, Some((1, true))), &[f, f, tt], &[f, u, f]);
        assert_eq!(g, [f, u, u]);
        // ψ true after a φ that is only unknown: not a definite witness.
        let g = run(interval(0, true, None), &[u, u, u], &[f, tt, f]);
        assert_eq!(g, [u, tt, u]);
    }
}

//! How long the execution of a set of routes must run for the executed
//! timed runs (Def. 7.1) to decide the tasks: the monitor judges the
//! finite word of an execution in the three-valued semantics of
//! `docs/semantics.md`, and a bounded formula is decided once the word has
//! a letter past its horizon.
//!
//! The horizon of `φ` is the sum of the finite upper bounds along its
//! deepest chain of nested temporal operators (`G[0,120] !obs ∧ F[10,25] p`
//! has horizon 120; `F[0,10] G[0,5] p` has 15); a formula with an unbounded
//! operator has none, and then two passes of the route's cycle after its
//! prefix are executed. Each robot needs the planned time of its first
//! visit past its horizon; the execution runs the largest of these, plus
//! a slack for manoeuvres, in whole sampling periods.

use mitl::{Formula, Time, Upper};

use crate::error::NavError;
use crate::route::Route;

/// The horizon of `formula`, `None` when an operator is unbounded.
pub fn horizon(formula: &Formula) -> Option<Time> {
    let bound = |i: &mitl::Interval| match i.upper() {
        Upper::Finite { bound, .. } => Some(bound),
        Upper::Infinite => None,
    };
    match formula {
        Formula::True | Formula::False | Formula::Atom(_) => Some(Time::ZERO),
        Formula::Not(f) => horizon(f),
        Formula::And(a, b) | Formula::Or(a, b) | Formula::Implies(a, b) | Formula::Iff(a, b) => {
            Some(horizon(a)?.max(horizon(b)?))
        }
        Formula::Eventually(i, f) | Formula::Always(i, f) => bound(i)?.checked_add(&horizon(f)?),
        Formula::Until(i, a, b) | Formula::Release(i, a, b) => {
            bound(i)?.checked_add(&horizon(a)?.max(horizon(b)?))
        }
    }
}

/// The planned time by which `route`'s word decides `formula`: its first
/// visit past the horizon, or the end of two cycle passes after the
/// prefix when the formula has no horizon. `None` on overflow.
pub fn decisive_time(route: &Route, formula: &Formula) -> Option<Time> {
    match horizon(formula) {
        Some(h) => (0..)
            .map_while(|l| route.visit(l))
            .find(|(_, t)| *t > h)
            .map(|v| v.1),
        None => {
            let cycles = route.period.checked_mul_int(2)?;
            route.times[route.cycle_start].checked_add(&cycles)
        }
    }
}

/// The sampling periods an execution of `routes` needs so that every
/// robot's executed run decides its formula: the largest decisive time,
/// times `1 + slack`, in periods of `h`, at most `max_periods`.
///
/// # Errors
/// [`NavError::Limit`] when that exceeds `max_periods` or overflows.
pub fn execution_periods(
    routes: &[Route],
    formulas: &[&Formula],
    h: Time,
    slack: f64,
    max_periods: u64,
) -> Result<u64, NavError> {
    let limit = || NavError::Limit {
        what: "the execution needed to decide the tasks".into(),
        limit: max_periods,
        setting: "execution_periods::max_periods",
    };
    let mut end = Time::ZERO;
    for (route, formula) in routes.iter().zip(formulas) {
        end = end.max(decisive_time(route, formula).ok_or_else(limit)?);
    }
    let periods = (end.to_f64() * (1.0 + slack.max(0.0)) / h.to_f64()).ceil();
    if !(periods.is_finite() && periods <= max_periods as f64) {
        return Err(limit());
    }
    Ok((periods as u64).max(1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ids::RoiId;

    fn t(n: u64) -> Time {
        Time::from_integer(n)
    }

    #[test]
    fn horizons() {
        let f = |s: &str| horizon(&mitl::parse(s).expect("formula"));
        assert_eq!(f("G[0,120] !obs && F[10,25] a && F[30,45] b"), Some(t(120)));
        assert_eq!(f("F[0,10] G[0,5] p"), Some(t(15)));
        assert_eq!(f("p U[1,3] (q && F[0,2] r)"), Some(t(5)));
        assert_eq!(f("G F[0,10] p"), None);
        assert_eq!(f("p"), Some(t(0)));
    }

    #[test]
    fn periods_cover_the_first_visit_past_the_horizon() {
        let route = Route {
            visits: vec![RoiId(0), RoiId(2), RoiId(0)],
            times: vec![t(0), t(18), t(36)],
            cycle_start: 1,
            period: t(36),
        };
        let f = mitl::parse("G[0,120] !obs && F[10,25] a").expect("formula");
        // Visits at 0, 18, 36, 54, 72, 90, 108, 126: the first past 120 is 126.
        assert_eq!(decisive_time(&route, &f), Some(t(126)));
        let h = Time::from_fraction(1, 10).expect("h");
        assert_eq!(
            execution_periods(std::slice::from_ref(&route), &[&f], h, 0.0, 10_000),
            Ok(1260)
        );
        assert_eq!(
            execution_periods(std::slice::from_ref(&route), &[&f], h, 0.5, 10_000),
            Ok(1890)
        );
        assert!(matches!(
            execution_periods(&[route], &[&f], h, 0.0, 1000),
            Err(NavError::Limit { limit: 1000, .. })
        ));
    }
}

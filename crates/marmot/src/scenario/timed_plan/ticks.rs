//! Why the times of a timed-plan scenario have no common integer tick.
//!
//! `planning` moves every weight and clock constant onto integer ticks of
//! `1/D`, `D` the least common denominator of them all, and accepts each
//! time only below `2³² − 1` ticks (so that sums along a lasso stay in
//! `u64`); beyond it, [`planning::PlanError::Overflow`] says no more. This
//! module says which written time is at fault, `D`, and the limit
//! (docs/planning.md, "Ticks").

use std::ops::Range;

use mitl::time::common_denominator;
use mitl::{Formula, Time, Upper};
use planning::Problem;

use super::raw::RawScenario;
use crate::input::{Located, Source};

/// The most ticks of one weight or constant that `planning` accepts.
const LIMIT: i128 = u32::MAX as i128;

/// A time of the scenario, what it is and where it is written.
struct Written {
    time: Time,
    what: String,
    span: Range<usize>,
}

/// The located explanation of a tick overflow of `problem`, read from `raw`.
pub fn explain(source: &Source, raw: &RawScenario, problem: &Problem) -> Located {
    if let Some(beta) = &raw.beta {
        let t = beta.get_ref();
        if u64::try_from(t.numer()).is_err() || u64::try_from(t.denom()).is_err() {
            return source.error_at(
                beta.span(),
                format!("`beta` = {t}: its numerator and denominator must each fit 64 bits"),
            );
        }
    }
    let times = written(raw, problem);
    let at = |w: &Written| {
        let (line, column) = source.line_col(w.span.start);
        format!("{} `{}` ({}:{line}:{column})", w.what, w.time, source.name)
    };
    let lcm = |ws: &[Written]| common_denominator(ws.iter().map(|w| &w.time));
    let Some(denominator) = lcm(&times) else {
        let first = (1..=times.len()).find(|&k| lcm(&times[..k]).is_none());
        return match first {
            Some(k) => overflow(source, &times[k - 1], &at),
            None => source.error("the common denominator of the times overflows"),
        };
    };
    let ticks = |w: &Written| w.time.numer().checked_mul(denominator / w.time.denom());
    let largest = times.iter().max_by_key(|w| ticks(w).unwrap_or(i128::MAX));
    let finest: Vec<String> = {
        let mut by_denominator: Vec<&Written> =
            times.iter().filter(|w| w.time.denom() > 1).collect();
        by_denominator.sort_by_key(|w| std::cmp::Reverse(w.time.denom()));
        by_denominator.dedup_by_key(|w| w.time.denom());
        by_denominator.iter().take(3).map(|w| at(w)).collect()
    };
    let message = |largest: &str, n: String| {
        format!(
            "the times need a tick of 1/{denominator} (the least common denominator of every weight and formula bound; the finest: {}); {largest} is then {n} ticks, not below the planner's limit of {LIMIT} (2^32 - 1) ticks per weight or constant; write the times with smaller denominators or values",
            finest.join(", ")
        )
    };
    match largest {
        Some(w) if ticks(w).is_none_or(|n| n >= LIMIT) => {
            let n = ticks(w).map_or("more than 2^127".to_string(), |n| n.to_string());
            source.error_at(w.span.clone(), message(&at(w), n))
        }
        _ => source.error(format!(
            "the weights and the formulas' constants do not fit one exact integer tick (1/{denominator}): a constant of the translated automata exceeds {LIMIT} ticks"
        )),
    }
}

/// The common denominator overflows `i128` at `w`.
fn overflow(source: &Source, w: &Written, at: &dyn Fn(&Written) -> String) -> Located {
    source.error_at(
        w.span.clone(),
        format!(
            "the least common denominator of the weights and formula bounds exceeds 2^127 at {}; the planner needs one integer tick for all of them, below {LIMIT} ticks each",
            at(w)
        ),
    )
}

/// Every weight and every bound of a formula's intervals, in file order
/// per agent, then the team's.
fn written(raw: &RawScenario, problem: &Problem) -> Vec<Written> {
    let mut out = Vec::new();
    for (entry, agent) in raw.agents.iter().zip(&problem.agents) {
        let a = entry.get_ref();
        for t in &a.transitions {
            let r = t.get_ref();
            out.push(Written {
                time: r.weight,
                what: format!("the weight of {} -> {} of agent `{}`", r.from, r.to, a.name),
                span: t.span(),
            });
        }
        let what = format!("a bound of the formula of agent `{}`", a.name);
        bounds(&agent.formula, &what, a.formula.span(), &mut out);
    }
    if let (Some(t), Some(team)) = (&raw.team, &problem.team) {
        bounds(team, "a bound of the team formula", t.span(), &mut out);
    }
    out
}

/// The positive bounds of the intervals of `f` and its subformulas.
fn bounds(f: &Formula, what: &str, span: Range<usize>, out: &mut Vec<Written>) {
    if let Some(i) = f.interval() {
        let upper = match i.upper() {
            Upper::Finite { bound, .. } => Some(bound),
            Upper::Infinite => None,
        };
        for time in std::iter::once(i.lower()).chain(upper) {
            if !time.is_zero() {
                out.push(Written {
                    time,
                    what: what.to_string(),
                    span: span.clone(),
                });
            }
        }
    }
    for c in f.children() {
        bounds(c, what, span.clone(), out);
    }
}

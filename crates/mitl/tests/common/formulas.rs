//! Random MITL formulas for property tests.

use mitl::{Formula, Interval, Time, Upper};
use proptest::prelude::*;

/// Small bounds in quarters, so that random intervals meet random word times often.
fn arb_time() -> impl Strategy<Value = Time> {
    (0u64..40).prop_map(|q| Time::from_fraction(q, 4).expect("nonzero denominator"))
}

/// Any legal (non-punctual) interval, bounded or not, with any closedness.
pub fn arb_interval() -> impl Strategy<Value = Interval> {
    let bounded =
        (arb_time(), 1u64..24, any::<bool>(), any::<bool>()).prop_map(|(lo, width, lc, uc)| {
            let hi = lo
                .checked_add(&Time::from_fraction(width, 4).expect("nonzero"))
                .expect("small");
            Interval::new(
                lo,
                lc,
                Upper::Finite {
                    bound: hi,
                    closed: uc,
                },
            )
            .expect("lo < hi")
        });
    let unbounded = (arb_time(), any::<bool>())
        .prop_map(|(lo, lc)| Interval::new(lo, lc, Upper::Infinite).expect("unbounded"));
    prop_oneof![
        2 => Just(Interval::UNBOUNDED),
        5 => bounded,
        2 => unbounded,
    ]
}

/// Formulas over the atoms `p`, `q`, `r` with at most `depth` nested operators.
pub fn arb_formula(depth: u32) -> impl Strategy<Value = Formula> {
    formulas_with(depth, 64, arb_interval().boxed())
}

/// Formulas over `p`, `q`, `r` using every connective and temporal operator,
/// at most `depth` nested operators and about `size` nodes, with intervals
/// drawn from `intervals`.
pub fn formulas_with(
    depth: u32,
    size: u32,
    intervals: BoxedStrategy<Interval>,
) -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![
        1 => Just(Formula::True),
        1 => Just(Formula::False),
        6 => prop_oneof![Just("p"), Just("q"), Just("r")].prop_map(Formula::atom),
    ];
    leaf.prop_recursive(depth, size, 2, move |inner| {
        let i = || intervals.clone();
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::and(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::or(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::implies(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::iff(a, b)),
            (i(), inner.clone()).prop_map(|(i, a)| Formula::eventually(i, a)),
            (i(), inner.clone()).prop_map(|(i, a)| Formula::always(i, a)),
            (i(), inner.clone(), inner.clone()).prop_map(|(i, a, b)| Formula::until(i, a, b)),
            (i(), inner.clone(), inner).prop_map(|(i, a, b)| Formula::release(i, a, b)),
        ]
    })
}

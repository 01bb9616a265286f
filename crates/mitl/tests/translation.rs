//! The MITL → TBA translation against the exact monitor: on random formulas
//! and random lasso words, in both semantics, the automaton accepts the word
//! exactly when `mitl::check` says the formula is satisfied.

mod common;

use common::formulas::formulas_with;
use common::words::{arb_lasso, lasso_from};
use mitl::tba::{accepts, degeneralize, translate, translate_within, Limits, Tba};
use mitl::{check, parse, Formula, Interval, Letter, Semantics, Time, TimedWord, Upper, Verdict};
use proptest::prelude::*;
use proptest::test_runner::Config;

const BOTH: [Semantics; 2] = [Semantics::Weak, Semantics::Strict];

fn q(n: u64) -> Time {
    Time::from_fraction(n, 4).expect("nonzero")
}

/// Intervals in quarters: `[0,∞)`, unbounded ones, and bounded ones with
/// `a ≤ b − a` (so `b/(b−a) ≤ 2` and testers stay small).
fn arb_small_interval() -> impl Strategy<Value = Interval> {
    let bounded =
        (0u64..5, 0u64..6, any::<bool>(), any::<bool>()).prop_map(|(lo, extra, lc, uc)| {
            let width = lo.max(1) + extra;
            Interval::new(
                q(lo),
                lc,
                Upper::Finite {
                    bound: q(lo + width),
                    closed: uc,
                },
            )
            .expect("lo < hi")
        });
    let unbounded = (0u64..8, any::<bool>())
        .prop_map(|(lo, lc)| Interval::new(q(lo), lc, Upper::Infinite).expect("unbounded"));
    prop_oneof![2 => Just(Interval::UNBOUNDED), 5 => bounded, 2 => unbounded]
}

/// Narrow bounded intervals in quarters, `a > b − a`: width 1-2 quarters,
/// lower bound up to 9 quarters, so `⌈b/(b−a)⌉` runs from 3 to 10 (the
/// many-slot regime of chains and groups).
fn arb_narrow_interval() -> BoxedStrategy<Interval> {
    narrow_intervals(1..=2, 0..=7)
}

/// Intervals refused before (`⌈b/(b−a)⌉ > 12`): width 1 quarter, lower bound
/// 12-16 quarters, so 13-17 slots.
fn arb_far_interval() -> BoxedStrategy<Interval> {
    narrow_intervals(1..=1, 10..=14)
}

/// Bounded intervals of `width` quarters from `width + 1 + extra` quarters on.
fn narrow_intervals(
    width: std::ops::RangeInclusive<u64>,
    extra: std::ops::RangeInclusive<u64>,
) -> BoxedStrategy<Interval> {
    (width, extra, any::<bool>(), any::<bool>())
        .prop_map(|(width, extra, lc, uc)| {
            let lo = width + 1 + extra;
            Interval::new(
                q(lo),
                lc,
                Upper::Finite {
                    bound: q(lo + width),
                    closed: uc,
                },
            )
            .expect("lo < hi")
        })
        .boxed()
}

/// Dense lassos (letters 1-2 quarters apart, up to 6 in the prefix and 4 in
/// the cycle), so that narrow windows far away hold many positions at once.
fn arb_dense_lasso() -> impl Strategy<Value = TimedWord> {
    let steps = |n: std::ops::RangeInclusive<usize>| prop::collection::vec((0u8..8, 1u64..=2), n);
    (0u64..4, steps(0..=6), steps(1..=4), 1u64..=4)
        .prop_map(|(first, pre, cyc, extra)| lasso_from(first, &pre, &cyc, extra))
}

fn agree(
    f: &Formula,
    tba: &Tba,
    word: &TimedWord,
    semantics: Semantics,
) -> Result<(), TestCaseError> {
    let expected = check(f, word, semantics).expect("small word") == Verdict::Satisfied;
    let got = accepts(tba, word).expect("small product");
    prop_assert_eq!(got, expected, "{} ({}) on {:?}", f, semantics, word);
    Ok(())
}

/// Automata beyond `max_locations` locations are skipped to keep the test fast.
fn small(max_locations: usize) -> Limits {
    Limits {
        max_untils: 4,
        max_atoms: 3,
        max_locations,
        max_edges: 20 * max_locations,
    }
}

fn property(cases: u32, depth: u32, words: usize, max_locations: usize) {
    let strategy = (
        formulas_with(depth, 16, arb_small_interval().boxed()),
        prop::collection::vec(arb_lasso(), words),
    );
    agreement(cases, max_locations, strategy);
}

/// Narrow intervals on dense and ordinary lassos.
fn narrow_property(cases: u32, depth: u32, words: usize, max_locations: usize) {
    let lassos = prop_oneof![2 => arb_dense_lasso(), 1 => arb_lasso()];
    let strategy = (
        formulas_with(depth, 8, arb_narrow_interval()),
        prop::collection::vec(lassos, words),
    );
    agreement(cases, max_locations, strategy);
}

/// Intervals of 13-17 slots on ordinary lassos (dense ones would hold so
/// many positions per window that the exact acceptance product explodes).
fn far_property(cases: u32, depth: u32, words: usize, max_locations: usize) {
    let strategy = (
        formulas_with(depth, 8, arb_far_interval()),
        prop::collection::vec(arb_lasso(), words),
    );
    agreement(cases, max_locations, strategy);
}

/// For every drawn formula and both semantics, the automaton (if within
/// `max_locations`) accepts each drawn word iff the monitor says it holds.
fn agreement(
    cases: u32,
    max_locations: usize,
    strategy: impl Strategy<Value = (Formula, Vec<TimedWord>)>,
) {
    let config = Config {
        cases,
        failure_persistence: None,
        max_global_rejects: cases * 4,
        ..Config::default()
    };
    proptest!(config, |((f, ws) in strategy)| {
        for semantics in BOTH {
            let tba = translate_within(&f, semantics, small(max_locations));
            prop_assume!(tba.is_ok(), "too large");
            let tba = tba.expect("checked");
            for w in &ws {
                agree(&f, &tba, w, semantics)?;
            }
        }
    });
}

#[test]
fn translation_agrees_with_the_monitor() {
    property(160, 2, 10, 600);
}

#[test]
#[ignore = "long run: cargo test -p mitl --release --test translation -- --ignored"]
fn translation_agrees_with_the_monitor_long() {
    property(1_500, 3, 10, 3_000);
}

#[test]
fn narrow_translation_agrees_with_the_monitor() {
    narrow_property(24, 2, 5, 400);
}

#[test]
#[ignore = "long run: cargo test -p mitl --release --test translation -- --ignored"]
fn narrow_translation_agrees_with_the_monitor_long() {
    narrow_property(400, 2, 10, 1_500);
}

#[test]
fn far_narrow_translation_agrees_with_the_monitor() {
    far_property(20, 2, 5, 700);
}

#[test]
#[ignore = "long run: cargo test -p mitl --release --test translation -- --ignored"]
fn far_narrow_translation_agrees_with_the_monitor_long() {
    far_property(200, 2, 10, 1_500);
}

fn t(s: &str) -> Time {
    s.parse().expect("time")
}

fn lasso(prefix: &[(&[&str], &str)], cycle: &[(&[&str], &str)], period: &str) -> TimedWord {
    let l = |xs: &[(&[&str], &str)]| {
        xs.iter()
            .map(|(p, x)| Letter::new(p.iter().copied(), t(x)))
            .collect()
    };
    TimedWord::lasso(l(prefix), l(cycle), t(period)).expect("valid lasso")
}

/// Translates `formula` in `semantics` and checks each word's expected
/// verdict against both the automaton and the monitor.
fn thesis(formula: &str, semantics: Semantics, words: &[(TimedWord, bool)]) -> Tba {
    let f = parse(formula).expect("parses");
    let tba = translate(&f, semantics).expect("translates");
    for (w, expected) in words {
        let monitor = check(&f, w, semantics).expect("decides") == Verdict::Satisfied;
        assert_eq!(
            monitor, *expected,
            "monitor: {formula} ({semantics}) on {w:?}"
        );
        assert_eq!(
            accepts(&tba, w),
            Ok(*expected),
            "TBA: {formula} ({semantics}) on {w:?}"
        );
        let single = degeneralize(&tba);
        assert_eq!(
            accepts(&single, w),
            Ok(*expected),
            "degeneralized: {formula} on {w:?}"
        );
    }
    tba
}

const E: &[&str] = &[];

#[test]
fn mission_within_10_to_25() {
    for sem in BOTH {
        thesis(
            "F[10,25] mission13",
            sem,
            &[
                (
                    lasso(&[(E, "0"), (&["mission13"], "12")], &[(E, "30")], "10"),
                    true,
                ),
                (
                    lasso(&[(E, "0"), (&["mission13"], "25")], &[(E, "30")], "10"),
                    true,
                ),
                (
                    lasso(&[(E, "0"), (&["mission13"], "9.5")], &[(E, "30")], "10"),
                    false,
                ),
                (lasso(&[(E, "0")], &[(&["mission13"], "26")], "5"), false),
                (lasso(&[], &[(&["mission13"], "0")], "7"), true),
            ],
        );
    }
}

fn meeting(semantics: Semantics) {
    let tba = thesis(
        "F[1.2,1.7] meet12",
        semantics,
        &[
            (
                lasso(&[(E, "0"), (&["meet12"], "1.5")], &[(E, "2")], "1"),
                true,
            ),
            (
                lasso(&[(E, "0"), (&["meet12"], "1.1")], &[(E, "1.8")], "1"),
                false,
            ),
            (
                lasso(&[(E, "0.1"), (&["meet12"], "1.8")], &[(E, "2")], "1"),
                true,
            ),
        ],
    );
    // Positive occurrence: only groups, `⌊1.7/0.5⌋ + 2 = 5` of them, two clocks each, and `y`.
    assert_eq!(tba.clocks().len(), 11);
}

#[test]
fn meeting_within_1_2_to_1_7() {
    meeting(Semantics::Weak);
    meeting(Semantics::Strict);
}

#[test]
fn no_obstacle_for_120() {
    for sem in BOTH {
        thesis(
            "G[0,120] !obs",
            sem,
            &[
                (
                    lasso(&[(E, "0"), (E, "60")], &[(&["obs"], "121")], "200"),
                    true,
                ),
                (
                    lasso(&[(E, "0"), (&["obs"], "120")], &[(E, "121")], "200"),
                    false,
                ),
                (lasso(&[], &[(E, "0"), (&["obs"], "150")], "200"), true),
            ],
        );
    }
}

#[test]
fn green_every_10() {
    for sem in BOTH {
        thesis(
            "G F[0,10] green",
            sem,
            &[
                (lasso(&[], &[(&["green"], "0"), (E, "1")], "3"), true),
                (lasso(&[(&["green"], "0")], &[(E, "1")], "1"), false),
                (lasso(&[], &[(&["green"], "0"), (E, "4")], "10"), true),
                (lasso(&[], &[(&["green"], "0"), (E, "0.25")], "10.5"), false),
            ],
        );
    }
}

#[test]
fn red_not_again_within_2() {
    // w₂ of Example 5.1: reds 2.5 apart; weakly the red position is its own witness.
    let w2 = lasso(&[(E, "0")], &[(E, "2"), (&["red"], "2.5")], "2.5");
    let close = lasso(
        &[(E, "0"), (&["red"], "2.5"), (&["red"], "3")],
        &[(E, "4.5")],
        "1",
    );
    thesis(
        "G (red -> G[0,2] !red)",
        Semantics::Weak,
        &[(w2.clone(), false), (close.clone(), false)],
    );
    thesis(
        "G (red -> G[0,2] !red)",
        Semantics::Strict,
        &[(w2, true), (close, false)],
    );
}

/// Letters at 0, 1, 2, 3, then every quarter from 3.5 to 4.75, then 6 (times
/// in quarters below), `p` exactly at the quarters in `ps`; a cycle without `p`
/// every 5.
fn quarter_word(ps: &[u64]) -> TimedWord {
    let times = [0u64, 4, 8, 12, 14, 15, 16, 17, 18, 19, 24];
    let pre: Vec<(u8, u64)> = times
        .iter()
        .zip(std::iter::once(&0).chain(&times))
        .map(|(&t, &before)| (u8::from(ps.contains(&t)), t - before))
        .collect();
    lasso_from(0, &pre, &[(0, 1)], 20)
}

/// `⌈4.25/0.25⌉ = 17` slots: refused before (the limit was 12), now
/// translated. (Dense words over such windows make the exact acceptance
/// product large; the property tests cover the many-slot regime.) About 80 s
/// in a debug build, so it runs with the long run.
#[test]
#[ignore = "long run: cargo test -p mitl --release --test translation -- --ignored"]
fn narrow_far_window() {
    let words = |f_holds: bool| {
        vec![
            (quarter_word(&[17]), f_holds),
            (quarter_word(&[16]), f_holds),
            (quarter_word(&[15, 18]), !f_holds),
            (quarter_word(&[]), !f_holds),
            (quarter_word(&[4, 8, 12, 14, 15, 18, 19, 24]), !f_holds),
        ]
    };
    for sem in BOTH {
        thesis("F[4,4.25] p", sem, &words(true));
        thesis("G[4,4.25] !p", sem, &words(false));
    }
    // Open ends: neither 4 nor 4.25 lies in (4, 4.25), and no position lies between.
    for sem in BOTH {
        thesis(
            "F(4,4.25) p",
            sem,
            &[(quarter_word(&[16]), false), (quarter_word(&[17]), false)],
        );
    }
}

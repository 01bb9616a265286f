//! The MITL → TBA translation against the exact monitor: on random formulas
//! and random lasso words, in both semantics, the automaton accepts the word
//! exactly when `mitl::check` says the formula is satisfied.

mod common;

use common::formulas::formulas_with;
use common::words::{arb_lasso, lasso_from};
use mitl::tba::{accepts, degeneralize, translate, translate_within, Limits, Tba};
use mitl::{check, parse, Formula, Interval, Letter, Semantics, Time, TimedWord, Upper, Verdict};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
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

/// Intervals `⟨0, b⟩` in quarters, `b` from 1 to 8 quarters, any closedness
/// (the `⟨0, b⟩` testers once nested; the strict semantics opens `0`).
fn arb_zero_interval() -> BoxedStrategy<Interval> {
    (1u64..=8, any::<bool>(), any::<bool>())
        .prop_map(|(b, lc, uc)| {
            Interval::new(
                q(0),
                lc,
                Upper::Finite {
                    bound: q(b),
                    closed: uc,
                },
            )
            .expect("0 < b")
        })
        .boxed()
}

/// Formulas of depth ≤ 2 whose untils all have `⟨0, b⟩` intervals (with
/// every connective, `↔` and negations, so both polarities), below an outer
/// `G`, `F` or `U` with a small interval: every inner until is nested, so its
/// tester is the `⟨0, b⟩` one, not the root one.
fn arb_nested_zero_formula() -> impl Strategy<Value = Formula> {
    let inner = || formulas_with(2, 8, arb_zero_interval());
    (0u8..4, arb_small_interval(), inner(), inner()).prop_map(|(k, i, a, b)| match k {
        0 => Formula::always(i, a),
        1 => Formula::eventually(i, a),
        2 => Formula::until(i, a, b),
        _ => Formula::not(Formula::release(i, a, b)),
    })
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
        nested_mostly(formulas_with(depth, 8, arb_narrow_interval())),
        prop::collection::vec(lassos, words),
    );
    agreement(cases, max_locations, strategy);
}

/// Intervals of 13-17 slots on ordinary lassos (dense ones would hold so
/// many positions per window that the exact acceptance product explodes).
fn far_property(cases: u32, depth: u32, words: usize, max_locations: usize) {
    let strategy = (
        nested_mostly(formulas_with(depth, 8, arb_far_interval())),
        prop::collection::vec(arb_lasso(), words),
    );
    agreement(cases, max_locations, strategy);
}

/// `f` itself (a quarter of the draws) or below an outer `G`, `F` or `U`
/// over `[0,∞)`: a root until gets the one-shot tester, so without the
/// outer operator most narrow untils would not reach the general tester
/// (chains and groups) these properties are about.
fn nested_mostly(f: impl Strategy<Value = Formula>) -> impl Strategy<Value = Formula> {
    (0u8..4, f).prop_map(|(k, f)| match k {
        0 => f,
        1 => Formula::always(Interval::UNBOUNDED, f),
        2 => Formula::eventually(Interval::UNBOUNDED, f),
        _ => Formula::until(Interval::UNBOUNDED, f.clone(), f),
    })
}

/// Nested `⟨0, b⟩` untils on dense and ordinary lassos.
fn zero_property(cases: u32, words: usize, max_locations: usize) {
    let lassos = prop_oneof![1 => arb_dense_lasso(), 1 => arb_lasso()];
    let strategy = (
        arb_nested_zero_formula(),
        prop::collection::vec(lassos, words),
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
fn zero_translation_agrees_with_the_monitor() {
    zero_property(400, 8, 600);
}

#[test]
#[ignore = "long run: cargo test -p mitl --release --test translation -- --ignored"]
fn zero_translation_agrees_with_the_monitor_long() {
    zero_property(800, 10, 3_000);
}

/// How often the drawn formulas contain each tester kind
/// (docs/translation.md): root untils with two-sided and unbounded
/// intervals, nested `⟨0, b⟩` untils, nested untils with `a > 0`.
#[derive(Debug, Default)]
struct KindCounts {
    root_two_sided: usize,
    root_unbounded: usize,
    nested_zero: usize,
    nested_window: usize,
}

/// Adds to `k` the kinds of the operators of `f`, `nested` if `f` is below
/// a temporal operator (the translation's notion, on the formula tree).
fn count_kinds(f: &Formula, nested: bool, k: &mut KindCounts) {
    if let Some(i) = f.interval() {
        let unbounded = i.upper() == Upper::Infinite;
        let zero = i.lower().is_zero() && !unbounded;
        match (nested, zero, unbounded) {
            (false, _, true) => k.root_unbounded += 1,
            (false, false, false) => k.root_two_sided += 1,
            (true, true, _) => k.nested_zero += 1,
            (true, false, _) => k.nested_window += 1,
            (false, true, _) => {}
        }
    }
    let below = nested || f.interval().is_some();
    f.children()
        .into_iter()
        .for_each(|c| count_kinds(c, below, k));
}

/// The number of formulas out of `n` drawn from `strategy` that contain each kind.
fn kind_distribution(strategy: impl Strategy<Value = Formula>, n: usize) -> KindCounts {
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut total = KindCounts::default();
    for _ in 0..n {
        let f = strategy.new_tree(&mut runner).expect("draws").current();
        let mut k = KindCounts::default();
        count_kinds(&f, false, &mut k);
        total.root_two_sided += usize::from(k.root_two_sided > 0);
        total.root_unbounded += usize::from(k.root_unbounded > 0);
        total.nested_zero += usize::from(k.nested_zero > 0);
        total.nested_window += usize::from(k.nested_window > 0);
    }
    total
}

/// The generators of the property tests reach every tester kind often: at
/// least a tenth of the main property's formulas have root untils with
/// two-sided and unbounded intervals and nested untils with `a > 0`; nested
/// `⟨0, b⟩` untils are rarer there (about 3 %), so the zero property draws
/// them in every formula.
#[test]
fn generators_reach_every_tester_kind() {
    let main = kind_distribution(formulas_with(2, 16, arb_small_interval().boxed()), 1_000);
    println!("main property: {main:?} of 1000");
    assert!(main.root_two_sided >= 100, "{main:?}");
    assert!(main.root_unbounded >= 100, "{main:?}");
    assert!(main.nested_zero >= 10, "{main:?}");
    assert!(main.nested_window >= 100, "{main:?}");
    let zero = kind_distribution(arb_nested_zero_formula(), 1_000);
    println!("zero property: {zero:?} of 1000");
    assert!(zero.nested_zero >= 500, "{zero:?}");
    let narrow = kind_distribution(
        nested_mostly(formulas_with(2, 8, arb_narrow_interval())),
        1_000,
    );
    println!("narrow property: {narrow:?} of 1000");
    assert!(narrow.nested_window >= 400, "{narrow:?}");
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
    // A root until: one clock, the time since the first position.
    assert_eq!(tba.clocks().len(), 1);
}

#[test]
fn meeting_within_1_2_to_1_7() {
    meeting(Semantics::Weak);
    meeting(Semantics::Strict);
}

/// The clocks of the common shapes: a root until (any interval) or an
/// until with `⟨0, b⟩` needs one clock, and the root untils share theirs.
#[test]
fn common_shapes_need_one_clock_per_kind() {
    let cases = [
        ("F[0,20] p", 1),
        ("G F[0,10] green", 1),
        ("p U[0,5] q", 1),
        ("G F[0,20] (meet1 && meet2)", 1),
        ("F[1.2,1.7] meet12 && G[0,2] !obs1", 1),
        ("F[10,25] mission13", 1),
        ("G (p -> F[0,5] q)", 1),
        ("G (p <-> F(0,5] q)", 2),
        ("G (p -> q U[0,5) r) && F[2,3] r", 2),
    ];
    for (text, clocks) in cases {
        for sem in BOTH {
            let tba = translate(&parse(text).expect("parses"), sem).expect("translates");
            println!(
                "{text} ({sem}): {} locations, {} edges, {} clocks",
                tba.locations().len(),
                tba.edges().len(),
                tba.clocks().len()
            );
            assert_eq!(tba.clocks().len(), clocks, "{text} ({sem})");
        }
    }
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
/// translated (below an until; at the root, one clock). (Dense words over such windows make the exact acceptance
/// product large; the property tests cover the many-slot regime.) Over a minute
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
    // At the root these get the one-shot tester; weakly `φ U φ` is `φ` at
    // position 0 and puts `φ` below an until, so its general tester (17
    // groups, 17 chains) is checked on the same words.
    thesis(
        "(F[4,4.25] p) U (F[4,4.25] p)",
        Semantics::Weak,
        &words(true),
    );
    thesis(
        "(G[4,4.25] !p) U (G[4,4.25] !p)",
        Semantics::Weak,
        &words(false),
    );
    // Open ends: neither 4 nor 4.25 lies in (4, 4.25), and no position lies between.
    for sem in BOTH {
        thesis(
            "F(4,4.25) p",
            sem,
            &[(quarter_word(&[16]), false), (quarter_word(&[17]), false)],
        );
    }
}

/// A narrow interval under both polarities (`<->` nested in `G`) needs a
/// tester with many clocks whose combined moves are long: the work is
/// counted before each combination is built, and the translation is
/// refused within its budget instead of growing for minutes.
#[test]
fn narrow_interval_under_mixed_polarity_is_refused_within_its_budget() {
    let started = std::time::Instant::now();
    let f = parse("G((p U[10,10.5] q) <-> r)").expect("parses");
    let limits = Limits {
        max_edges: 20_000,
        ..Limits::default()
    };
    let e = translate_within(&f, Semantics::Weak, limits).expect_err("too large");
    assert!(
        matches!(e, mitl::tba::TranslateError::TooMuchWork(20_000, 1, 20_000)),
        "{e}"
    );
    assert!(started.elapsed().as_secs() < 20, "{:?}", started.elapsed());
}

//! The monitor against the thesis's examples, a naive transcription of
//! Def. 2.14, the soundness of its finite-word verdicts, and the identities
//! that define the derived operators.

mod common;

use common::formulas::{arb_formula, arb_interval};
use common::naive;
use common::words::{
    arb_finite, arb_finite_with_extension, arb_lasso, arb_observed_with_extension, quarters,
};
use mitl::{
    check, Formula, Interval, Letter, Monitor, MonitorError, Semantics, Time, TimedWord, Upper,
    Verdict,
};
use proptest::prelude::*;
use proptest::test_runner::Config;

const BOTH: [Semantics; 2] = [Semantics::Weak, Semantics::Strict];

fn t(s: &str) -> Time {
    s.parse().expect("time")
}

fn closed(a: &str, b: &str) -> Interval {
    Interval::new(
        t(a),
        true,
        Upper::Finite {
            bound: t(b),
            closed: true,
        },
    )
    .expect("legal")
}

fn letter(props: &[&str], time: &str) -> Letter {
    Letter::new(props.iter().copied(), t(time))
}

fn lasso(prefix: &[(&[&str], &str)], cycle: &[(&[&str], &str)], period: &str) -> TimedWord {
    let l = |xs: &[(&[&str], &str)]| xs.iter().map(|(p, x)| letter(p, x)).collect();
    TimedWord::lasso(l(prefix), l(cycle), t(period)).expect("valid lasso")
}

fn atom(a: &str) -> Formula {
    Formula::atom(a)
}

fn always(f: Formula) -> Formula {
    Formula::always(Interval::UNBOUNDED, f)
}

fn verdicts(f: &Formula, w: &TimedWord) -> [Verdict; 2] {
    BOTH.map(|s| check(f, w, s).expect("small times"))
}

use Verdict::{Inconclusive, Satisfied, Violated};

// ---------------------------------------------------------------- (a) thesis

/// Example 2.1: r₁ and r₂ of the WTS of Fig. 2.4.
fn r1() -> TimedWord {
    lasso(&[], &[(&["green"], "0"), (&[], "1")], "3")
}

fn r2() -> TimedWord {
    lasso(
        &[],
        &[(&["green"], "0"), (&[], "1"), (&[], "2.5"), (&[], "3")],
        "5",
    )
}

#[test]
fn example_2_1_eventually_green_holds_on_r1() {
    let phi1 = Formula::eventually(closed("2", "5"), atom("green"));
    assert_eq!(verdicts(&phi1, &r1()), [Satisfied, Satisfied]);
}

#[test]
fn example_2_1_always_green_fails_on_r2() {
    let phi2 = Formula::always(closed("0", "5"), atom("green"));
    assert_eq!(verdicts(&phi2, &r2()), [Violated, Violated]);
}

/// Example 5.1: w₁ = r₁ of Fig. 5.1 (same word as r₂ above), w₂ = r₂, and the
/// collective word w_G.
fn w2() -> TimedWord {
    lasso(&[(&[], "0")], &[(&[], "2"), (&["red"], "2.5")], "2.5")
}

fn w_g() -> TimedWord {
    lasso(
        &[
            (&["green"], "0"),
            (&[], "1"),
            (&[], "2"),
            (&["red"], "2.5"),
            (&["red"], "3"),
            (&[], "4.5"),
        ],
        &[
            (&["green", "red"], "5"),
            (&["red"], "6"),
            (&[], "7"),
            (&["red"], "7.5"),
            (&["red"], "8"),
            (&[], "9.5"),
        ],
        "5",
    )
}

fn red_then_no_red_for(b: &str) -> Formula {
    always(Formula::implies(
        atom("red"),
        Formula::always(closed("0", b), Formula::not(atom("red"))),
    ))
}

#[test]
fn example_5_1_local_specifications() {
    let phi1 = always(Formula::eventually(closed("0", "10"), atom("green")));
    assert_eq!(verdicts(&phi1, &r2()), [Satisfied, Satisfied]);
    // Red at 2.5 and again at 5: 2.5 ≤ 5 time units apart.
    assert_eq!(
        verdicts(&red_then_no_red_for("5"), &w2()),
        [Violated, Violated]
    );
}

#[test]
fn example_5_1_no_red_for_2_holds_on_w2_only_in_strict_semantics() {
    // Reds are 2.5 apart, so "no other red within 2" holds; but weakly the
    // window [0,2] of □ contains the red position itself.
    assert_eq!(
        verdicts(&red_then_no_red_for("2"), &w2()),
        [Violated, Satisfied]
    );
}

#[test]
fn example_5_1_collective_word() {
    // Red at 2.5 and 3: fails on w_G in both semantics, as the thesis says.
    assert_eq!(
        verdicts(&red_then_no_red_for("2"), &w_g()),
        [Violated, Violated]
    );
    // green ∧ red at 5, 10, 15, …: every position sees the next one within
    // 5 time units; strictly, from one green ∧ red the next is exactly 5 later,
    // still inside the closed [0,5].
    let phi_g = always(Formula::eventually(
        closed("0", "5"),
        Formula::and(atom("green"), atom("red")),
    ));
    assert_eq!(verdicts(&phi_g, &w_g()), [Satisfied, Satisfied]);
    // With an open upper end, the strict reading fails at 5 (next one at 10).
    let open = Interval::new(
        t("0"),
        true,
        Upper::Finite {
            bound: t("5"),
            closed: false,
        },
    )
    .expect("legal");
    let phi_open = always(Formula::eventually(
        open,
        Formula::and(atom("green"), atom("red")),
    ));
    assert_eq!(verdicts(&phi_open, &w_g()), [Violated, Violated]);
}

#[test]
fn the_monitor_agrees_with_the_naive_evaluator_on_the_examples() {
    let cases = [
        (Formula::eventually(closed("2", "5"), atom("green")), r1()),
        (Formula::always(closed("0", "5"), atom("green")), r2()),
        (red_then_no_red_for("5"), w2()),
        (red_then_no_red_for("2"), w2()),
        (red_then_no_red_for("2"), w_g()),
    ];
    for (f, w) in &cases {
        for s in BOTH {
            let expected = if naive::check_lasso(f, w, s) {
                Satisfied
            } else {
                Violated
            };
            assert_eq!(check(f, w, s), Ok(expected), "{f:?} {s}");
        }
    }
}

// ----------------------------------------------------------- exact corners

#[test]
fn huge_bounds_over_tiny_periods_are_exact() {
    // p at every 3rd letter of a cycle of period 3/1000: F[10^9, 10^9 + 1/1000) p
    // holds iff some p lies in that window; the window starts exactly at a p.
    let w = TimedWord::lasso(
        vec![],
        vec![
            letter(&["p"], "0"),
            letter(&[], "0.001"),
            letter(&[], "0.002"),
        ],
        t("0.003"),
    )
    .expect("valid");
    let window = |a: &str, a_closed: bool, b: &str, b_closed: bool| {
        Interval::new(
            t(a),
            a_closed,
            Upper::Finite {
                bound: t(b),
                closed: b_closed,
            },
        )
        .expect("legal")
    };
    let f = |i| Formula::eventually(i, atom("p"));
    // 999_999_999.999 = 333_333_333_333 periods: a p.
    let at_p = "999999999.999";
    assert_eq!(
        verdicts(&f(window(at_p, true, "999999999.9995", true)), &w),
        [Satisfied, Satisfied]
    );
    assert_eq!(
        verdicts(&f(window(at_p, false, "999999999.9995", true)), &w),
        [Violated, Violated]
    );
    assert_eq!(
        verdicts(&f(window("999999999.9985", false, at_p, false)), &w),
        [Violated, Violated]
    );
    assert_eq!(
        verdicts(&f(window("999999999.9985", false, at_p, true)), &w),
        [Satisfied, Satisfied]
    );
    // An unbounded window starting past every p but one repetition later.
    let late = Interval::new(t("1000000000"), false, Upper::Infinite).expect("legal");
    assert_eq!(verdicts(&f(late), &w), [Satisfied, Satisfied]);
    // G (p U[10^9, inf) q) fails (no q at all), and q U p holds.
    let never = Formula::until(late, Formula::True, atom("q"));
    assert_eq!(verdicts(&never, &w), [Violated, Violated]);
}

#[test]
fn until_needs_its_left_operand_across_the_cycle_wrap() {
    // Cycle p, p, q (period 3): from the last p of one repetition, q is next.
    // p U[2,3] q at 0: q at 2 (window), p on [0,2). Strictly: p on (0,2).
    let w = lasso(
        &[(&["p"], "0")],
        &[(&["p"], "1"), (&["q"], "2"), (&["p"], "3")],
        "3",
    );
    let f = Formula::until(closed("2", "3"), atom("p"), atom("q"));
    assert_eq!(verdicts(&f, &w), [Satisfied, Satisfied]);
    // G (p || q) and G (p -> F[0,2] q): q's recur every 3 units, and the
    // p at residue 2 (time 3, 6, …) sees its q 2 units later, past the wrap.
    let g = always(Formula::implies(
        atom("p"),
        Formula::eventually(closed("0", "2"), atom("q")),
    ));
    assert_eq!(verdicts(&g, &w), [Satisfied, Satisfied]);
    // G (!q U[0,3] q) holds: from every position the next q is within 3 and
    // !q holds until it (strictly, also from a q); G (r U q) fails at p's.
    let nq = Formula::until(closed("0", "3"), Formula::not(atom("q")), atom("q"));
    assert_eq!(verdicts(&always(nq), &w), [Satisfied, Satisfied]);
    let h = always(Formula::until(Interval::UNBOUNDED, atom("r"), atom("q")));
    assert_eq!(verdicts(&h, &w), [Violated, Violated]);
}

#[test]
fn overflow_is_reported_not_wrapped() {
    // Denominators 2^62 - 57 (prime) and 2^61 - 1 (prime): their lcm overflows i128.
    let a = Time::from_fraction(1, (1 << 62) - 57).expect("nonzero");
    let b = Time::from_fraction(1, (1 << 61) - 1).expect("nonzero");
    let c = Time::from_fraction(1, (1 << 59) - 55).expect("nonzero");
    let w = TimedWord::finite(vec![
        Letter::new(["p"], a),
        Letter::new(["p"], b.checked_add(&a).expect("small")),
        Letter::new(["p"], c.checked_add(&t("1")).expect("small")),
    ])
    .expect("valid");
    let f = Formula::eventually(Interval::UNBOUNDED, atom("p"));
    let e = check(&f, &w, Semantics::Weak).expect_err("overflow");
    assert_eq!(e, MonitorError::Overflow);
    assert!(e.to_string().contains("too large or too precise"), "{e}");
}

// --------------------------------------------------- (b) naive evaluator

fn naive_agrees(f: &Formula, w: &TimedWord, s: Semantics) -> Result<(), TestCaseError> {
    let expected = if naive::check_lasso(f, w, s) {
        Satisfied
    } else {
        Violated
    };
    prop_assert_eq!(check(f, w, s), Ok(expected), "{:?} on {:?}", f, w);
    Ok(())
}

proptest! {
    #![proptest_config(Config { cases: 3000, ..Config::default() })]

    #[test]
    fn weak_monitor_matches_naive_evaluator(f in arb_formula(4), w in arb_lasso()) {
        naive_agrees(&f, &w, Semantics::Weak)?;
    }

    #[test]
    fn strict_monitor_matches_naive_evaluator(f in arb_formula(4), w in arb_lasso()) {
        naive_agrees(&f, &w, Semantics::Strict)?;
    }
}

proptest! {
    #![proptest_config(Config { cases: 500_000, ..Config::default() })]

    /// The long run (500,000 cases per semantics, 1,000,000 in all):
    /// `cargo test -p mitl --release -- --ignored`.
    #[test]
    #[ignore = "long: run with --release -- --ignored"]
    fn long_weak_monitor_matches_naive_evaluator(f in arb_formula(4), w in arb_lasso()) {
        naive_agrees(&f, &w, Semantics::Weak)?;
    }

    #[test]
    #[ignore = "long: run with --release -- --ignored"]
    fn long_strict_monitor_matches_naive_evaluator(f in arb_formula(4), w in arb_lasso()) {
        naive_agrees(&f, &w, Semantics::Strict)?;
    }
}

// ------------------------------------------- (c) finite words: soundness

/// The formula with every unbounded interval `⟨a, ∞)` replaced by `⟨a, a + 2]`.
fn bounded_only(f: &Formula) -> Formula {
    let bound = |i: &Interval| match i.upper() {
        Upper::Finite { .. } => *i,
        Upper::Infinite => Interval::new(
            i.lower(),
            i.lower_closed(),
            Upper::Finite {
                bound: i.lower().checked_add(&t("2")).expect("small"),
                closed: true,
            },
        )
        .expect("legal"),
    };
    let b = |g: &Formula| Box::new(bounded_only(g));
    match f {
        Formula::True | Formula::False | Formula::Atom(_) => f.clone(),
        Formula::Not(a) => Formula::Not(b(a)),
        Formula::And(x, y) => Formula::And(b(x), b(y)),
        Formula::Or(x, y) => Formula::Or(b(x), b(y)),
        Formula::Implies(x, y) => Formula::Implies(b(x), b(y)),
        Formula::Iff(x, y) => Formula::Iff(b(x), b(y)),
        Formula::Eventually(i, x) => Formula::Eventually(bound(i), b(x)),
        Formula::Always(i, x) => Formula::Always(bound(i), b(x)),
        Formula::Until(i, x, y) => Formula::Until(bound(i), b(x), b(y)),
        Formula::Release(i, x, y) => Formula::Release(bound(i), b(x), b(y)),
    }
}

/// The largest sum of upper bounds along a nesting path (bounded formulas).
fn bound_sum(f: &Formula) -> Time {
    let below = f
        .children()
        .into_iter()
        .map(bound_sum)
        .max()
        .unwrap_or(Time::ZERO);
    match f.interval().map(|i| i.upper()) {
        Some(Upper::Finite { bound, .. }) => below.checked_add(&bound).expect("small"),
        _ => below,
    }
}

proptest! {
    #![proptest_config(Config { cases: 2000, ..Config::default() })]

    /// A definite verdict on a finite word holds on every continuation, here
    /// a random lasso extending it.
    #[test]
    fn finite_verdicts_are_sound((w, e) in arb_finite_with_extension(), f in arb_formula(4)) {
        for s in BOTH {
            let on_prefix = check(&f, &w, s).expect("small");
            let on_lasso = check(&f, &e, s).expect("small");
            prop_assert_ne!(on_lasso, Inconclusive);
            if on_prefix != Inconclusive {
                prop_assert_eq!(on_prefix, on_lasso, "{:?} on {:?} then {:?}", f, w, e);
            }
        }
    }

    /// A word observed until `end` (no letter after its last one up to
    /// `end`): a definite verdict holds on every continuation with letters
    /// after `end` only, it is the plain finite verdict when `end` is the
    /// last letter's time, and it is never less definite than that.
    #[test]
    fn observed_verdicts_are_sound(
        (w, end, e) in arb_observed_with_extension(),
        f in arb_formula(4),
    ) {
        let last = w.prefix().last().expect("non-empty").time;
        for s in BOTH {
            let monitor = Monitor::new(&f, s);
            let observed = monitor.check_observed(&w, &end).expect("small");
            let plain = monitor.check(&w).expect("small");
            let on_lasso = monitor.check(&e).expect("small");
            if observed != Inconclusive {
                prop_assert_eq!(observed, on_lasso, "{:?} on {:?} until {} then {:?}", f, w, end, e);
            }
            if plain != Inconclusive {
                prop_assert_eq!(observed, plain);
            }
            prop_assert_eq!(monitor.check_observed(&w, &last).expect("small"), plain);
        }
    }

    /// With bounded intervals only, a word spanning the sum of the upper
    /// bounds along every nesting path decides the formula, and the verdict
    /// is that of any continuation.
    #[test]
    fn finite_verdicts_are_complete_for_long_enough_words(f in arb_formula(4), e in arb_lasso()) {
        let f = bounded_only(&f);
        let need = bound_sum(&f);
        let mut n = 1;
        let letters = loop {
            let letters = e.unroll(n).expect("small");
            let span = letters[n - 1].time.checked_sub(&letters[0].time).expect("later");
            if span >= need {
                break letters;
            }
            n += 1;
        };
        let w = TimedWord::finite(letters).expect("valid");
        for s in BOTH {
            let v = check(&f, &w, s).expect("small");
            prop_assert_ne!(v, Inconclusive, "{:?} on {:?}", f, w);
            prop_assert_eq!(v, check(&f, &e, s).expect("small"));
        }
    }
}

#[test]
fn finite_words_are_three_valued() {
    let w = TimedWord::finite(vec![
        letter(&["p"], "0"),
        letter(&[], "1"),
        letter(&["q"], "4"),
    ])
    .expect("valid");
    let weak = |f: &Formula| check(f, &w, Semantics::Weak).expect("small");
    let fp = |i| Formula::eventually(i, atom("q"));
    assert_eq!(weak(&fp(closed("0", "4"))), Satisfied);
    assert_eq!(weak(&fp(closed("0", "3"))), Violated);
    // τ(0) + 5 > 4: a q could still come after the last letter.
    assert_eq!(weak(&fp(closed("4.5", "5"))), Inconclusive);
    assert_eq!(weak(&always(atom("p"))), Violated);
    assert_eq!(
        weak(&Formula::always(closed("0", "4"), Formula::not(atom("r")))),
        Satisfied
    );
    assert_eq!(weak(&always(Formula::not(atom("r")))), Inconclusive);
    // Observed until 6 with nothing after 4: no r can come in [0, 5.5].
    let no_r = Formula::always(closed("0", "5.5"), Formula::not(atom("r")));
    let monitor = Monitor::new(&no_r, Semantics::Weak);
    assert_eq!(monitor.check(&w), Ok(Inconclusive));
    assert_eq!(monitor.check_observed(&w, &t("6")), Ok(Satisfied));
    assert_eq!(monitor.check_observed(&w, &t("5")), Ok(Inconclusive));
    // p fails at 1, so no later q can witness p U q, observed or not.
    let pu = |b: &str| Formula::until(closed("0", b), atom("p"), atom("r"));
    assert_eq!(weak(&pu("10")), Violated);
    assert_eq!(
        weak(&Formula::until(Interval::UNBOUNDED, atom("p"), atom("r"))),
        Violated
    );
    // Incomplete by design: a tautology the three-valued logic cannot see.
    let fr = Formula::eventually(Interval::UNBOUNDED, atom("r"));
    assert_eq!(
        weak(&Formula::or(fr.clone(), Formula::not(fr))),
        Inconclusive
    );
    // Strictly, an until at the last letter only has unobserved witnesses.
    let strict = check(&fp(Interval::UNBOUNDED), &w, Semantics::Strict).expect("small");
    assert_eq!(strict, Satisfied);
    let last = TimedWord::finite(vec![letter(&["q"], "0")]).expect("valid");
    assert_eq!(
        check(&fp(Interval::UNBOUNDED), &last, Semantics::Strict),
        Ok(Inconclusive)
    );
    assert_eq!(
        check(&fp(closed("0", "1")), &last, Semantics::Weak),
        Ok(Satisfied)
    );
}

// ------------------------------------------------- (d) equivalences

fn same_verdicts(a: &Formula, b: &Formula, w: &TimedWord) -> Result<(), TestCaseError> {
    for s in BOTH {
        let (x, y) = (Monitor::new(a, s).check(w), Monitor::new(b, s).check(w));
        prop_assert_eq!(x, y, "{:?} vs {:?} on {:?} ({})", a, b, w, s);
    }
    Ok(())
}

fn arb_word() -> impl Strategy<Value = TimedWord> {
    prop_oneof![3 => arb_lasso(), 1 => arb_finite(6)]
}

proptest! {
    #![proptest_config(Config { cases: 1000, ..Config::default() })]

    #[test]
    fn eventually_is_true_until(i in arb_interval(), f in arb_formula(3), w in arb_word()) {
        same_verdicts(
            &Formula::eventually(i, f.clone()),
            &Formula::until(i, Formula::True, f),
            &w,
        )?;
    }

    #[test]
    fn always_is_not_eventually_not(i in arb_interval(), f in arb_formula(3), w in arb_word()) {
        same_verdicts(
            &Formula::always(i, f.clone()),
            &Formula::not(Formula::eventually(i, Formula::not(f))),
            &w,
        )?;
    }

    #[test]
    fn release_is_the_dual_of_until(
        i in arb_interval(),
        a in arb_formula(2),
        b in arb_formula(2),
        w in arb_word(),
    ) {
        same_verdicts(
            &Formula::release(i, a.clone(), b.clone()),
            &Formula::not(Formula::until(i, Formula::not(a), Formula::not(b))),
            &w,
        )?;
    }
}

proptest! {
    #![proptest_config(Config { cases: 2000, ..Config::default() })]

    /// Negation normal form preserves verdicts, in both semantics, on lassos
    /// and (three-valued) on finite words.
    #[test]
    fn nnf_preserves_verdicts(f in arb_formula(4), w in arb_word()) {
        same_verdicts(&f, &mitl::nnf(&f), &w)?;
    }
}

#[test]
fn quarters_fixture_is_exact() {
    assert_eq!(quarters(6), t("1.5"));
}

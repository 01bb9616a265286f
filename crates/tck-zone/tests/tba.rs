//! The single-automaton exports (`mitl::tba::tck`): formulas whose
//! satisfiability over timed words is known by the semantics of MITL give
//! the matching verdict with the labels `accepting,div` (the `div` process
//! makes an accepting cycle also let time diverge), and the exports of random
//! formulas stay inside the subset.
//!
//! The export had a bug, fixed in `4ff3aad` (see `docs/tck-zone.md`): the
//! labels sit on locations a process may stay in, so an automaton that
//! stopped in an accepting location while `div` cycled alone was accepted
//! (and `div` could stay in `div1` while the automaton looped without time
//! passing). `an_automaton_that_stops_is_not_accepted` checks the fix.

use mitl::tba::tck::to_tck;
use mitl::tba::{translate_within, Limits, Tba};
use mitl::{parse, translate, Formula, Semantics, Time, Wts};
use planning::{solve, Agent, Options, Outcome, Problem};
use proptest::prelude::*;
use tck_zone::{check, CheckError, Verdict};

fn labels() -> Vec<String> {
    vec!["accepting".into(), "div".into()]
}

fn export(formula: &str) -> String {
    let f = parse(formula).expect("formula");
    let tba = translate(&f, Semantics::Weak).expect("translates");
    to_tck(&tba, "phi").expect("exports")
}

fn verdict_of(text: &str) -> Verdict {
    check(text, &labels(), 200_000)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .verdict
}

fn verdict(formula: &str) -> Verdict {
    let text = export(formula);
    check(&text, &labels(), 200_000)
        .unwrap_or_else(|e| panic!("{formula}: {e}\n{text}"))
        .verdict
}

#[test]
fn known_satisfiable_formulas_are_non_empty() {
    for f in ["true", "p", "G F p", "G F[0,1] p", "F[1,2] p", "p U[2,3] q"] {
        assert_eq!(verdict(f), Verdict::NonEmpty, "{f}");
    }
}

/// `F[0,1] p && G !p` is unsatisfiable, but its automaton may stop in its
/// accepting location `[pending | forbid]`: before `4ff3aad` the export was
/// non-empty while `div` cycled alone.
#[test]
fn an_automaton_that_stops_is_not_accepted() {
    assert_eq!(verdict_of(&export("F[0,1] p && G !p")), Verdict::Empty);
}

#[test]
fn known_unsatisfiable_formulas_are_empty() {
    for f in [
        "false",
        "p && !p",
        "F[0,1] p && G !p",
        "G p && F !p",
        "(G[0,2] p) && F[0,1] !p",
    ] {
        assert_eq!(verdict(f), Verdict::Empty, "{f}");
    }
}

fn arb_formula() -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![Just("p"), Just("q")].prop_map(Formula::atom);
    leaf.prop_recursive(2, 6, 2, |inner| {
        let i = || {
            (0u64..3, 1u64..3).prop_map(|(a, w)| {
                mitl::Interval::new(
                    mitl::Time::from_integer(a),
                    true,
                    mitl::Upper::Finite {
                        bound: mitl::Time::from_integer(a + w),
                        closed: true,
                    },
                )
                .expect("a < b")
            })
        };
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Formula::and(a, b)),
            (i(), inner.clone()).prop_map(|(i, a)| Formula::eventually(i, a)),
            (i(), inner.clone(), inner).prop_map(|(i, a, b)| Formula::until(i, a, b)),
        ]
    })
}

/// The WTS with one state per letter over `p`, `q` and every transition of
/// weight 1/2: each of its runs' words is a timed word over `p`, `q`.
fn complete_wts() -> Wts {
    let letters: [&[&str]; 4] = [&[], &["p"], &["q"], &["p", "q"]];
    let states = letters
        .iter()
        .enumerate()
        .map(|(i, l)| (format!("s{i}"), l.iter().map(|a| a.to_string()).collect()))
        .collect();
    let half = Time::from_fraction(1, 2).expect("nonzero");
    let transitions = (0..4)
        .flat_map(|a| (0..4).map(move |b| (format!("s{a}"), None, format!("s{b}"), half)))
        .collect();
    let initial: Vec<String> = (0..4).map(|i| format!("s{i}")).collect();
    Wts::new(states, &initial, transitions).expect("valid")
}

/// Small automata only, so that each random case stays CI-sized.
const LIMITS: Limits = Limits {
    max_untils: 3,
    max_atoms: 2,
    max_locations: 100,
    max_edges: 1_000,
};

fn small_tba(f: &Formula) -> Option<Tba> {
    translate_within(f, Semantics::Weak, LIMITS).ok()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    /// A run of the complete WTS satisfying φ (found by the planner) is a
    /// timed word satisfying φ, so the automaton's export (with the fix) is
    /// non-empty; the converse needs words the WTS cannot make.
    #[test]
    fn a_planned_word_makes_the_export_non_empty(f in arb_formula()) {
        let problem = Problem {
            agents: vec![Agent {
                name: "a".into(),
                wts: complete_wts(),
                formula: f.clone(),
                propositions: ["p", "q"].map(String::from).into(),
            }],
            team: None,
            semantics: Semantics::Weak,
        };
        let Some(tba) = small_tba(&f) else { return Ok(()) };
        let options = Options { max_states: 5_000, limits: LIMITS, ..Options::default() };
        let planned = matches!(solve(&problem, &options, &mut ()), Ok(Outcome::Satisfiable(..)));
        let text = to_tck(&tba, "phi").expect("exports");
        match check(&text, &labels(), 2_000) {
            Ok(r) => { prop_assert!(!planned || r.verdict == Verdict::NonEmpty, "{}: planned, but the export is empty", f) }
            Err(CheckError::TooManyStates(_)) => {}
            Err(e) => prop_assert!(false, "{}: {}", f, e),
        }
    }

    #[test]
    fn exports_of_random_formulas_are_inside_the_subset(f in arb_formula()) {
        let Some(tba) = small_tba(&f) else { return Ok(()) };
        let text = to_tck(&tba, "phi").expect("exports");
        match check(&text, &labels(), 2_000) {
            Ok(_) | Err(CheckError::TooManyStates(_)) => {}
            Err(e) => prop_assert!(false, "{}: {}\n{}", f, e, text),
        }
    }
}

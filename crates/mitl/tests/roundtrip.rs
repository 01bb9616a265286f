//! Properties of the printer and of NNF on random formulas: printing then
//! parsing gives the formula back, and NNF has the promised shape.

mod common;

use common::formulas::arb_formula;
use mitl::{nnf, nnf_size, parse, Formula};
use proptest::prelude::*;

/// Whether `f` uses only the constructors NNF may produce, with `Not` on atoms only.
fn is_nnf(f: &Formula) -> bool {
    match f {
        Formula::True | Formula::False | Formula::Atom(_) => true,
        Formula::Not(a) => matches!(**a, Formula::Atom(_)),
        Formula::Implies(..) | Formula::Iff(..) => false,
        Formula::And(..)
        | Formula::Or(..)
        | Formula::Eventually(..)
        | Formula::Always(..)
        | Formula::Until(..)
        | Formula::Release(..) => f.children().into_iter().all(is_nnf),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn printing_then_parsing_is_the_identity(f in arb_formula(5)) {
        let text = f.to_string();
        prop_assert_eq!(parse(&text), Ok(f), "printed as {}", text);
    }

    #[test]
    fn printing_is_a_fixed_point(f in arb_formula(5)) {
        let text = f.to_string();
        let again = parse(&text).map(|g| g.to_string());
        prop_assert_eq!(again, Ok(text));
    }

    #[test]
    fn nnf_has_only_the_allowed_constructors(f in arb_formula(5)) {
        let n = nnf(&f);
        prop_assert!(is_nnf(&n), "{} gave {}", f, n);
    }

    #[test]
    fn nnf_is_idempotent(f in arb_formula(5)) {
        let n = nnf(&f);
        prop_assert_eq!(nnf(&n), n);
    }

    #[test]
    fn nnf_ignores_double_negation(f in arb_formula(5)) {
        prop_assert_eq!(nnf(&Formula::not(Formula::not(f.clone()))), nnf(&f));
    }

    #[test]
    fn nnf_of_a_negation_is_the_dual(f in arb_formula(5)) {
        // Negating twice through NNF returns to the NNF of f.
        let neg = nnf(&Formula::not(f.clone()));
        prop_assert_eq!(nnf(&Formula::not(neg)), nnf(&f));
    }

    #[test]
    fn nnf_size_predicts_the_normal_form(f in arb_formula(5)) {
        prop_assert_eq!(nnf_size(&f), nnf(&f).size() as u64);
        prop_assert_eq!(nnf_size(&Formula::not(f.clone())), nnf(&Formula::not(f)).size() as u64);
    }
}

#[test]
fn nnf_applies_each_duality() {
    let cases = [
        ("!true", "false"),
        ("!false", "true"),
        ("!!p", "p"),
        ("!(p && q)", "!p || !q"),
        ("!(p || q)", "!p && !q"),
        ("p -> q", "!p || q"),
        ("!(p -> q)", "p && !q"),
        ("p <-> q", "(!p || q) && (p || !q)"),
        ("!(p <-> q)", "p && !q || !p && q"),
        ("!F[1,2] p", "G[1,2] !p"),
        ("!G(0,3) p", "F(0,3) !p"),
        ("!(p U[2,inf) q)", "!p R[2,inf) !q"),
        ("!(p R q)", "!p U !q"),
        ("G (p -> F[0,5] q)", "G (!p || F[0,5] q)"),
    ];
    for (src, expected) in cases {
        let f = parse(src).expect("valid");
        assert_eq!(nnf(&f), parse(expected).expect("valid"), "{src}");
    }
}

/// Inputs found by `fuzz/` (see docs/fuzzing.md), kept as regression cases.
#[test]
fn fuzz_regressions() {
    // A `<->`-heavy input that made the fuzz target's NNF check slow and
    // memory-hungry (out-of-memory report on 2026-12-12): it parses, round
    // trips, and has a normal form whose size the target now bounds.
    let src = "G (re|truefre|oqeqes<->!st ->truep U[5/620,3)uefre->!st ->truep U[5/620,3)uefre|oqeqesfalset ->truefre|oqeqes<->!!!!!!!!eqes<->!st ->truep U[5/620,3)uefre->!st ->truep U[5/620,3)uefre|oqeqesfalset ->truefre|oqeqes<->!!!!!!!!!!p U[5/620,3)uefre|oqeqesfals->true U[7/620,3)uefre|oqeqesfalset ->truefre|oqeqes<->!!!!!!!!!!p U[5/620,3)ualwaysqeqesfals->oqeqes<->!!!!!!!!!!p U[5/620,3)ualwaysqeqesfals->ruefre|oqeqes<->!!!!!!!!!!!!p U[0/620,3)uefru|oqeqesfalset ->truefre|oqeqes<->!!!!!!!!!!p U[5/620,3)uefre|oqeqesfalset <->!!!!euest ->truefre|oqeqes<->!st ->truefre|oqeqes<->!!!!!!!!!!!!p U[5/620,3)uefrreeqof||oqeqes<->!!!!!!!!!!!!! ttW)";
    let f = parse(src).expect("valid");
    assert_eq!(parse(&f.to_string()), Ok(f.clone()));
    let n = nnf(&f);
    assert!(is_nnf(&n));
    assert_eq!(nnf(&n), n);
}

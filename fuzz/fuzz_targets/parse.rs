//! Fuzzes `mitl::parse` with arbitrary text.
//!
//! Asserts, for every input: parsing does not panic; a parsed formula prints
//! to text that parses back to the same formula; its negation normal form is
//! computed without panicking and is idempotent; an error renders with a
//! caret. See docs/fuzzing.md.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mitl::Formula;

/// Formulas whose NNF would exceed this many nodes are not normalised: each
/// `<->` doubles its operands, so nested ones blow up by design, not by bug.
const NNF_BUDGET: u64 = 10_000;

fuzz_target!(|data: &[u8]| {
    // Invalid UTF-8 is still fed, with replacement characters, to exercise
    // the unknown-character path on multi-byte input.
    let src = String::from_utf8_lossy(data);
    match mitl::parse(&src) {
        Ok(f) => check_formula(&src, &f),
        Err(e) => {
            let shown = e.render(&src);
            assert!(shown.contains('^'), "no caret in {shown:?}");
        }
    }
});

fn check_formula(src: &str, f: &Formula) {
    let text = f.to_string();
    assert_eq!(
        mitl::parse(&text).as_ref(),
        Ok(f),
        "{src:?} printed as {text:?} does not parse back"
    );
    if nnf_size_bound(f) <= NNF_BUDGET {
        let n = mitl::nnf(f);
        assert_eq!(mitl::nnf(&n), n, "nnf is not idempotent on {src:?}");
    }
}

/// An upper bound on the size of `nnf(f)`, saturating.
fn nnf_size_bound(f: &Formula) -> u64 {
    let sum = |a: &Formula, b: &Formula| nnf_size_bound(a).saturating_add(nnf_size_bound(b));
    match f {
        Formula::True | Formula::False | Formula::Atom(_) => 2,
        Formula::Not(a) => nnf_size_bound(a),
        Formula::Eventually(_, a) | Formula::Always(_, a) => nnf_size_bound(a).saturating_add(1),
        Formula::Iff(a, b) => sum(a, b).saturating_mul(2).saturating_add(3),
        Formula::And(a, b)
        | Formula::Or(a, b)
        | Formula::Implies(a, b)
        | Formula::Until(_, a, b)
        | Formula::Release(_, a, b) => sum(a, b).saturating_add(1),
    }
}

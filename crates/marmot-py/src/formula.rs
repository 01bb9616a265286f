//! Formulas from text, with the messages of `marmot formula`.

use marmot::input::formula_text::parse_formula;
use mitl::{Formula, Semantics};

use crate::Error;

/// Parses `text`; the message points a caret at the problem, as
/// `marmot formula TEXT` does.
pub fn parse(text: &str) -> Result<Formula, Error> {
    parse_formula(text).map_err(|e| Error(format!("formula: {e}")))
}

/// The negation normal form (`marmot formula --nnf`), at most `max_nodes`
/// nodes (the default of `--max-nnf-nodes`: [`MAX_NNF_NODES`]).
pub fn nnf(formula: &Formula, max_nodes: u64) -> Result<Formula, Error> {
    Ok(marmot::commands::formula::nnf(formula, max_nodes)?)
}

pub use marmot::commands::formula::MAX_NNF_NODES;

/// `"weak"` (Def. 2.14) or `"strict"`.
pub fn semantics(name: &str) -> Result<Semantics, Error> {
    name.parse()
        .map_err(|e: mitl::semantics::UnknownSemantics| Error(format!("semantics: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parse_error_points_into_the_text() {
        let e = parse("G (red ->").expect_err("incomplete");
        assert!(e.0.starts_with("formula: 1:"), "{e}");
        assert!(e.0.contains('^'), "{e}");
    }

    #[test]
    fn nnf_pushes_negations_to_the_atoms() {
        let f = parse("!(F[0,2] p)").expect("parses");
        let n = nnf(&f, MAX_NNF_NODES).expect("small");
        assert_eq!(n, parse("G[0,2] !p").expect("parses"));
        let e = nnf(&f, 2).expect_err("over the limit");
        assert!(e.0.contains("the limit is 2"), "{e}");
    }

    #[test]
    fn semantics_are_named() {
        assert_eq!(semantics("strict"), Ok(Semantics::Strict));
        assert!(semantics("lax").is_err());
    }
}

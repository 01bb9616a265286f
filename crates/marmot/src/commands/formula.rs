//! `marmot formula`: parse, print canonically, and normalise.

use serde_json::json;

use crate::cli::FormulaArgs;
use crate::input::formula_text::parse_formula;
use crate::report::{Answer, Report};

/// Parses the formula and reports its canonical form, NNF, atoms and size.
pub fn run(args: &FormulaArgs) -> anyhow::Result<Report> {
    let formula = parse_formula(&args.formula).map_err(|e| anyhow::anyhow!("formula: {e}"))?;
    let nnf = mitl::nnf(&formula);
    let mut text = format!("{formula}\n");
    if args.nnf {
        text += &format!("nnf: {nnf}\n");
    }
    let summary = json!({
        "formula": formula.to_string(),
        "nnf": nnf.to_string(),
        "atoms": formula.atoms(),
        "size": formula.size(),
        "depth": formula.depth(),
    });
    Ok(Report {
        answer: Answer::Positive,
        summary,
        text,
        files: Vec::new(),
    })
}

//! `marmot formula`: parse, print canonically, and normalise.

use mitl::Formula;
use serde_json::json;

use crate::cli::FormulaArgs;
use crate::input::formula_text::parse_formula;
use crate::report::{Answer, Report};

/// The default of `--max-nnf-nodes`.
pub const MAX_NNF_NODES: u64 = 1_000_000;

/// Parses the formula and reports its canonical form, atoms and size, and
/// with `--nnf` its negation normal form.
pub fn run(args: &FormulaArgs) -> anyhow::Result<Report> {
    let formula = parse_formula(&args.formula).map_err(|e| anyhow::anyhow!("formula: {e}"))?;
    let mut text = format!("{formula}\n");
    let mut summary = json!({
        "formula": formula.to_string(),
        "atoms": formula.atoms(),
        "size": formula.size(),
        "depth": formula.depth(),
    });
    if args.nnf {
        let nnf = nnf(&formula, args.max_nnf_nodes)?;
        text += &format!("nnf: {nnf}\n");
        summary["nnf"] = json!(nnf.to_string());
    }
    Ok(Report::new(Answer::Positive, summary, text))
}

/// The negation normal form of `formula`, refused past `max_nodes` nodes.
pub fn nnf(formula: &Formula, max_nodes: u64) -> anyhow::Result<Formula> {
    let nodes = mitl::nnf_size(formula);
    anyhow::ensure!(
        nodes <= max_nodes,
        "formula: its negation normal form would have {nodes} nodes (nested `<->` double \
         their operands); the limit is {max_nodes} (--max-nnf-nodes raises it)"
    );
    Ok(mitl::nnf(formula))
}

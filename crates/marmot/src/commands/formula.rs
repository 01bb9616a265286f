//! `marmot formula`: parse, print canonically, and normalise.

use serde_json::json;

use crate::cli::FormulaArgs;
use crate::input::formula_text::parse_formula;
use crate::report::{Answer, Report};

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
        let nodes = mitl::nnf_size(&formula);
        anyhow::ensure!(
            nodes <= args.max_nnf_nodes,
            "formula: its negation normal form would have {nodes} nodes (nested `<->` double \
             their operands); the limit is {} (--max-nnf-nodes raises it)",
            args.max_nnf_nodes
        );
        let nnf = mitl::nnf(&formula);
        text += &format!("nnf: {nnf}\n");
        summary["nnf"] = json!(nnf.to_string());
    }
    Ok(Report::new(Answer::Positive, summary, text))
}

//! `marmot translate`: an MITL formula as a timed Büchi automaton (Def. 2.15),
//! printed as JSON, Graphviz DOT or TChecker input.

use mitl::tba::{dot, tck, Tba};
use serde_json::{json, Value};

use crate::cli::{AutomatonFormat, TranslateArgs};
use crate::input::formula_text::parse_formula;
use crate::report::{Answer, Format, OutputFile, Report};

/// Translates `--formula` and reports the automaton in `--to`'s format.
///
/// In `--format text` the automaton goes to standard output and its size to
/// standard error, so that `marmot translate ... > a.tck` leaves a clean file.
pub fn run(args: &TranslateArgs) -> anyhow::Result<Report> {
    let formula = parse_formula(&args.formula).map_err(|e| anyhow::anyhow!("--formula: {e}"))?;
    let tba =
        mitl::translate(&formula, args.semantics).map_err(|e| anyhow::anyhow!("--formula: {e}"))?;
    let stats = stats(&tba);
    // The JSON format is `mitl`'s serde support (docs/translation.md).
    let json = serde_json::to_value(&tba)?;
    let (text, extension) = match args.to {
        AutomatonFormat::Json => (serde_json::to_string_pretty(&json)? + "\n", "json"),
        AutomatonFormat::Dot => (dot::to_dot(&tba), "dot"),
        AutomatonFormat::Tck => (tck::to_tck(&tba, "mitl")?, "tck"),
    };
    if args.output.format() == Format::Text {
        eprintln!(
            "{formula} ({} semantics): {} locations, {} edges, {} clocks, largest constant {}, {} acceptance sets",
            args.semantics,
            stats["locations"],
            stats["edges"],
            stats["clocks"],
            tba.largest_constant(),
            stats["acceptance_sets"]
        );
    }
    let automaton = match args.to {
        AutomatonFormat::Json => json,
        _ => Value::String(text.clone()),
    };
    let summary = json!({
        "formula": formula.to_string(),
        "to": extension,
        "stats": stats,
        "automaton": automaton,
    });
    let mut report = Report::new(Answer::Positive, summary, text.clone());
    report.files.push(OutputFile {
        name: format!("automaton.{extension}").into(),
        contents: text,
    });
    report.facts.use_semantics(args.semantics);
    Ok(report)
}

/// Locations, edges, clocks, largest constant, acceptance sets.
pub fn stats(tba: &Tba) -> Value {
    json!({
        "locations": tba.locations().len(),
        "edges": tba.edges().len(),
        "clocks": tba.clocks().len(),
        "largest_constant": tba.largest_constant().to_string(),
        "acceptance_sets": tba.acceptance().len(),
    })
}

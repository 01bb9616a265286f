//! `marmot translate`: an MITL formula as a timed Büchi automaton (Def. 2.15),
//! printed as JSON, Graphviz DOT or TChecker input.

use mitl::tba::{dot, tck, AcceptanceSet, ClockConstraint, Tba};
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
    let (text, extension) = match args.to {
        AutomatonFormat::Json => (
            serde_json::to_string_pretty(&automaton_json(&tba))? + "\n",
            "json",
        ),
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
        AutomatonFormat::Json => automaton_json(&tba),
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

/// The automaton as JSON: exact constants as strings (`"3/2"`), clocks by name.
pub fn automaton_json(tba: &Tba) -> Value {
    let constraints = |cs: &[ClockConstraint]| -> Value {
        cs.iter()
            .map(|c| json!({"clock": tba.clocks()[c.clock.index()], "op": c.cmp.symbol(), "bound": c.bound.to_string()}))
            .collect()
    };
    let locations: Vec<Value> = tba
        .locations()
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let id = mitl::tba::LocId(i as u32);
            json!({"id": i, "name": name, "initial": tba.initial().contains(&id), "invariant": constraints(tba.invariant(id))})
        })
        .collect();
    let edges: Vec<Value> = tba
        .edges()
        .iter()
        .map(|e| {
            json!({
                "source": e.source.index(),
                "target": e.target.index(),
                "letter": {"present": e.letter.present, "absent": e.letter.absent},
                "guard": constraints(&e.guard),
                "resets": e.resets.iter().map(|c| tba.clocks()[c.index()].clone()).collect::<Vec<_>>(),
            })
        })
        .collect();
    let acceptance: Vec<Value> = tba
        .acceptance()
        .iter()
        .map(|a| match a {
            AcceptanceSet::Edges(s) => json!({"kind": "edges", "members": s}),
            AcceptanceSet::Locations(s) => json!({"kind": "locations", "members": s.iter().map(|l| l.index()).collect::<Vec<_>>()}),
        })
        .collect();
    json!({
        "atoms": tba.atoms(),
        "clocks": tba.clocks(),
        "locations": locations,
        "edges": edges,
        "acceptance": acceptance,
    })
}

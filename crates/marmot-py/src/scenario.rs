//! Scenarios of every kind, from a file or from a table (the TOML scenario's
//! fields as a JSON object), run by the code `marmot run` runs
//! ([`marmot::commands::run::run_source`]); the result is `summary.json`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use marmot::input::log::Log;
use marmot::input::{Located, Source};
use marmot::report::header::Stamp;
use marmot::report::Report;
use marmot::scenario::RunOptions;
use serde_json::Value;

use crate::table_path::key_path;
use crate::Error;

/// Where a scenario comes from.
#[derive(Clone, Debug)]
pub enum Scenario {
    /// A scenario file; relative paths in it resolve against its directory.
    File(PathBuf),
    /// The file's fields; relative paths resolve against the working directory.
    Table(Value),
}

/// The name messages give a scenario passed as a table.
const TABLE_NAME: &str = "<scenario table>";

impl Scenario {
    /// The scenario's text, as `marmot run` would read it.
    fn source(&self) -> Result<Source, Error> {
        match self {
            Scenario::File(path) => Ok(Source::read(path)?),
            Scenario::Table(value) => Ok(Source {
                name: TABLE_NAME.to_string(),
                dir: PathBuf::from("."),
                text: toml_text(value)?,
            }),
        }
    }
}

impl Scenario {
    /// `e` as the user can read it: an error of a table is located by the
    /// key path of the entry (`agents[0].formula`), not by a line of the
    /// TOML `text` the table was run as.
    fn located(&self, e: Located, text: &str) -> Error {
        let path = match (self, e.position) {
            (Scenario::Table(_), Some((line, column))) => key_path(text, line, column),
            _ => None,
        };
        match path {
            Some(path) => Error(format!("{TABLE_NAME} at `{path}`: {}", e.message)),
            None => e.into(),
        }
    }
}

/// `value`, an object, as TOML text (null has no TOML form).
fn toml_text(value: &Value) -> Result<String, Error> {
    if !value.is_object() {
        return Err(Error(format!(
            "{TABLE_NAME}: a scenario is a table (a dict), not {value}"
        )));
    }
    toml::to_string(value).map_err(|e| Error(format!("{TABLE_NAME}: {e}")))
}

/// Runs `scenario` as `marmot run` does, with its `--semantics`,
/// `--max-states` and `--max-memory` in `options` (`write_files` is set
/// here), and returns its `summary.json`; with `out`, writes every file
/// `marmot run --out DIR` writes there.
pub fn run(scenario: &Scenario, out: Option<&Path>, options: RunOptions) -> Result<Value, Error> {
    Ok(report(scenario, out, out.is_some(), options)?.summary)
}

/// A trace of a run: one CSV file of `--out` timed by a `t` column
/// (the traces `run.mcap` carries too), as columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The file's path in the output directory, without `.csv`.
    pub name: String,
    /// The column names, `t` among them.
    pub columns: Vec<String>,
    /// One row of values per sample, one value per column.
    pub rows: Vec<Vec<f64>>,
}

/// [`run`], and the run's traces (rendered even without `out`).
pub fn run_with_traces(
    scenario: &Scenario,
    out: Option<&Path>,
    options: RunOptions,
) -> Result<(Value, Vec<Trace>), Error> {
    let report = report(scenario, out, true, options)?;
    let traces = report
        .files
        .iter()
        .filter_map(|file| {
            let name = file.name.to_string_lossy().replace('\\', "/");
            let stem = name.strip_suffix(".csv")?.to_string();
            let source = Source::embedded(&name, &file.contents);
            let log = Log::from_csv(&source, "t", usize::MAX).ok()?;
            Some(Trace {
                name: stem,
                columns: log.columns,
                rows: log.rows,
            })
        })
        .collect();
    Ok((report.summary, traces))
}

/// The stamped report of `scenario` under `options`, its files rendered when
/// `render`, and written into `out` when given.
fn report(
    scenario: &Scenario,
    out: Option<&Path>,
    render: bool,
    options: RunOptions,
) -> Result<Report, Error> {
    let started = Instant::now();
    let source = scenario.source()?;
    let options = RunOptions {
        write_files: render,
        ..options
    };
    let mut report = marmot::commands::run::run_source(&source, options)
        .map_err(|e| scenario.located(e, &source.text))?;
    report.stamp(Stamp {
        command: "run",
        wall: started.elapsed(),
    });
    if let Some(dir) = out {
        report.write(dir)?;
    }
    Ok(report)
}

/// Plans a timed-plan problem (Problem 5.1) given as the scenario's fields
/// (`kind` may be left out) under `options`, as [`run`].
pub fn plan(problem: Value, options: RunOptions) -> Result<Value, Error> {
    let mut problem = problem;
    match problem.get("kind") {
        None => {
            if let Some(table) = problem.as_object_mut() {
                table.insert("kind".into(), Value::from("timed-plan"));
            }
        }
        Some(kind) if kind == "timed-plan" => {}
        Some(kind) => {
            return Err(Error(format!(
                "{TABLE_NAME}: plan() takes timed-plan problems, not kind {kind}; run() takes every kind"
            )))
        }
    }
    run(&Scenario::Table(problem), None, options)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Example 5.1's agent 2 alone: pi1 -2-> pi2 -0.5-> pi3(red) -2-> pi2.
    fn agent2() -> Value {
        json!({
            "semantics": "strict",
            "agents": [{
                "name": "agent2",
                "formula": "G (red -> G[0,2] !red)",
                "initial": ["pi1"],
                "states": [{"name": "pi1"}, {"name": "pi2"}, {"name": "pi3", "labels": ["red"]}],
                "transitions": [
                    {"from": "pi1", "to": "pi2", "weight": 2.0},
                    {"from": "pi2", "to": "pi3", "weight": 0.5},
                    {"from": "pi3", "to": "pi2", "weight": 2.0},
                ],
            }],
        })
    }

    #[test]
    fn a_plan_has_the_header_of_a_run() {
        let summary = plan(agent2(), RunOptions::default()).expect("plans");
        assert_eq!(summary["command"], "run");
        assert_eq!(summary["kind"], "timed-plan");
        assert_eq!(summary["passed"], true);
    }

    #[test]
    fn traces_are_the_timed_csv_files() {
        let template = marmot::scenario::TEMPLATES
            .iter()
            .find(|(kind, _)| *kind == "formation")
            .map(|(_, text)| *text)
            .expect("a formation template");
        let table: Value = toml::from_str(template).expect("TOML");
        let (summary, traces) =
            run_with_traces(&Scenario::Table(table), None, RunOptions::default()).expect("runs");
        assert_eq!(summary["kind"], "formation");
        let agents = traces
            .iter()
            .find(|t| t.name == "agents")
            .expect("agents.csv");
        assert_eq!(agents.columns[0], "t");
        assert!(agents.rows.len() > 1);
        assert!(agents.rows.iter().all(|r| r.len() == agents.columns.len()));
    }

    #[test]
    fn errors_name_the_table() {
        let mut bad = agent2();
        bad["agents"][0]["formula"] = json!("G (red ->");
        let e = plan(bad, RunOptions::default()).expect_err("bad formula");
        assert!(e.0.starts_with(TABLE_NAME), "{e}");
        let e = plan(json!({"kind": "monitor"}), RunOptions::default()).expect_err("wrong kind");
        assert!(e.0.contains("run() takes every kind"), "{e}");
        let e = run(&Scenario::Table(json!([1])), None, RunOptions::default())
            .expect_err("not a table");
        assert!(e.0.contains("a scenario is a table"), "{e}");
    }
}

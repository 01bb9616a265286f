//! `kind = "navigation"`: scalable time-constrained planning between regions
//! of interest with NMPC-realised transitions (thesis Chapter 7). See
//! `docs/scenarios.md` for every key; in short:
//!
//! ```toml
//! kind = "navigation"
//! [workspace]    # lower, upper: the box W
//! [[rois]]       # name, centre, radius, labels (for every robot), unsafe
//! [[classes]]    # name, model (as tube-nmpc's [model]), position, radius, rest,
//!                # input, velocity, sampling, horizon, substeps, q, r, p, integral, tube
//! [[robots]]     # name, class, start (a RoI) | position | initial, sensing, labels, formula
//! [random]       # instead of [[rois]] and [[robots]]: a random workspace and team
//! [transitions]  # time_limit (Algorithm 2)
//! [planning]     # dwell, replan_rounds (Algorithm 3)
//! [execution]    # duration, samples_per_period, margin, disturbance, tube (default of [[classes]] tube)
//! [thesis]       # transition_times as printed, compared in the summary
//! ```
//!
//! The file is read into `raw` types (or `generate`d), `build` validates
//! them into a [`navigation::Team`]; [`run`] computes the transition tables
//! (Algorithm 2), plans every robot on its own WTS, runs Algorithm 3 with
//! the online execution as its closed loop, checks the final execution,
//! and reports the `summary` with its figures.

mod build;
#[allow(dead_code)] // until `run` writes `figures::files` (the lead wires it)
mod figures;
mod generate;
mod raw;
mod settings;
mod summary;

use std::time::{Duration, Instant};

use control::decentralized::InProcess;
use navigation::pipeline::{run as pipeline, Outcome};
use navigation::{execute, transition_tables, Execution, Route};

use self::build::Built;
use self::generate::{generate, Body};
use self::raw::RawScenario;
use self::settings::Settings;
use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::Report;

/// Wall-clock times of the steps.
pub(super) struct Timings {
    tables: Duration,
    total: Duration,
    executions: Vec<Duration>,
}

/// Reads, validates, plans, executes and checks a navigation scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let built = read_team(source, &raw)?;
    let settings = Settings::read(source, &raw, &built, options)?;
    let started = Instant::now();
    progress::stage("transition times (Algorithm 2)");
    let tables = transition_tables(&built.team, &settings.transitions)
        .map_err(|e| settings.locate(source, &built, &e))?;
    let tables_time = started.elapsed();
    let mut executions = Vec::new();
    let executor = |routes: &[Route]| -> Result<Execution, navigation::NavError> {
        let begun = Instant::now();
        progress::stage(&format!(
            "plans done; execution {} of the team (Algorithm 3)",
            executions.len() + 1
        ));
        let formulas: Vec<&mitl::Formula> =
            built.team.robots().iter().map(|r| &r.formula).collect();
        let periods = settings.periods(routes, &formulas, built.h)?;
        let mut transport = InProcess::new(built.team.robots().len());
        let mut execution = settings.execution.clone();
        execution.periods = periods;
        let result = execute(&built.team, routes, &mut transport, &execution);
        executions.push(begun.elapsed());
        result
    };
    let outcome: Outcome = pipeline(&built.team, tables, executor, &settings.pipeline)
        .map_err(|e| settings.locate(source, &built, &e))?;
    let timings = Timings {
        tables: tables_time,
        total: started.elapsed(),
        executions,
    };
    let mut report = summary::report(
        &raw,
        &built,
        &outcome,
        &timings,
        settings.pipeline.semantics,
        &settings.execution.tubes,
    );
    if options.write_files {
        report.files =
            figures::files(&built.team, &outcome).map_err(|e| source.error(e.to_string()))?;
        report.animation = figures::animation(&built.team, &outcome, &settings.execution.tubes);
        report.words = figures::words(&built.team, &outcome);
    } else if !options.quiet {
        eprintln!(
            "hint: figures and traces: add --out DIR (index.html, workspace.svg, inputs-*.svg, timeline-*.svg, CSV)"
        );
    }
    Ok(report)
}

/// The team from `[[rois]]` and `[[robots]]`, or from `[random]`.
fn read_team(source: &Source, raw: &RawScenario) -> Result<Built, Located> {
    let Some(random) = &raw.random else {
        return build::build(source, raw, &raw.rois, &raw.robots);
    };
    if !raw.rois.is_empty() || !raw.robots.is_empty() {
        return Err(source.error_at(
            random.span(),
            "`[random]` draws the RoI and robots: remove `[[rois]]` and `[[robots]]`",
        ));
    }
    let class = raw
        .classes
        .first()
        .ok_or_else(|| source.error("the scenario has no `[[classes]]`"))?;
    let body = Body {
        class: class.get_ref().name.get_ref().clone(),
        radius: class.get_ref().radius,
    };
    let ws = raw.workspace.get_ref();
    let generated = generate(source, random, &ws.lower, &ws.upper, &body)?;
    build::build(source, raw, &generated.rois, &generated.robots)
}

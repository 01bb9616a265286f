//! `kind = "timed-plan"`: cooperative timed planning with individual and
//! team MITL tasks over weighted transition systems (thesis Chapter 5,
//! Problem 5.1), solved exactly by [`planning::solve()`].
//!
//! ```toml
//! kind = "timed-plan"
//! semantics = "weak"                  # or "strict"
//! team = "G F[0,20] (meet1 && meet2)" # optional
//! beta = 1                            # optional: cost = prefix + beta * cycle
//! [[agents]]
//! name = "a1"
//! formula = "G F[0,10] green && G !obs"
//! propositions = ["green", "obs"]     # optional: atoms besides the labels
//! initial = ["s0"]
//! states = [{ name = "s0", labels = ["green"] }, { name = "s1" }]
//! transitions = [{ from = "s0", to = "s1", weight = 1 }, { from = "s1", to = "s0", weight = "3/2" }]
//! ```
//!
//! `marmot run` exits 0 with the plan when the tasks are satisfiable, 1 with
//! the product that became empty when not.

mod raw;
mod summary;
mod ticks;

use std::collections::BTreeSet;
use std::time::Instant;

use mitl::{Formula, Time, Wts, WtsError};
use planning::{solve, tck_exports, Agent, Options, Outcome, PlanError, Problem, Progress};

use super::RunOptions;
use crate::input::formula_text::parse_formula_in;
use crate::input::wts_file::RawTransition;
use crate::input::{Located, Source};
use crate::report::{OutputFile, Report};
use raw::{RawAgent, RawScenario};

/// Runs a timed-plan scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let (problem, spans) = build(source, &raw, options)?;
    let beta = raw
        .beta
        .as_ref()
        .map_or(Time::from_integer(1), |b| *b.get_ref());
    if beta.is_zero() {
        let span = raw.beta.as_ref().map(|b| b.span()).unwrap_or_default();
        return Err(source.error_at(
            span,
            "`beta` must be positive: it weighs the cycle duration",
        ));
    }
    for (key, limit) in [
        ("max_states", &raw.max_states),
        ("max_memory", &raw.max_memory),
    ] {
        if let Some(limit) = limit.as_ref().filter(|l| *l.get_ref() == 0) {
            return Err(source.error_at(
                limit.span(),
                format!("`{key}` must be at least 1: it bounds what the planner may store"),
            ));
        }
    }
    let max_states = options
        .max_states
        .or(raw.max_states.as_ref().map(|l| *l.get_ref()))
        .unwrap_or(Options::default().max_states);
    let max_bytes = options
        .max_memory
        .or(raw.max_memory.as_ref().map(|l| *l.get_ref()))
        .map_or(Options::default().max_bytes, |mib| {
            mib.saturating_mul(1 << 20)
        });
    let settings = Options {
        beta,
        max_states,
        max_bytes,
        ..Options::default()
    };
    let started = Instant::now();
    let outcome = solve(&problem, &settings, &mut Explored::default()).map_err(|e| match e {
        PlanError::Overflow => ticks::explain(source, &raw, &problem),
        e => located(source, &spans, e),
    })?;
    let mut report = summary::report(source, &raw, &problem, &outcome, beta, started.elapsed());
    if let (true, Outcome::Satisfiable(plan, _)) = (options.write_files, &outcome) {
        report.files =
            summary::timelines(&problem, plan).map_err(|e| source.error(e.to_string()))?;
        report.words = summary::words(&problem, plan);
    }
    if options.write_files && raw.tck {
        let exports = tck_exports(&problem, &settings).map_err(|e| located(source, &spans, e))?;
        let mut checks = serde_json::Map::new();
        for e in exports {
            let command = format!(
                "tck-liveness -a couvscc -l {} products/{}",
                e.labels.join(","),
                e.name
            );
            checks.insert(e.name.clone(), serde_json::Value::String(command));
            report.files.push(OutputFile {
                name: format!("products/{}", e.name).into(),
                contents: e.text,
            });
        }
        report.summary["tck"] = serde_json::Value::Object(checks);
    }
    Ok(report)
}

/// Where each agent and formula is written, for errors.
struct Spans {
    names: Vec<String>,
    agents: Vec<std::ops::Range<usize>>,
    formulas: Vec<std::ops::Range<usize>>,
    team: Option<std::ops::Range<usize>>,
}

fn build(
    source: &Source,
    raw: &RawScenario,
    options: RunOptions,
) -> Result<(Problem, Spans), Located> {
    if raw.agents.is_empty() {
        return Err(source.error("the scenario has no `[[agents]]`"));
    }
    let mut agents = Vec::with_capacity(raw.agents.len());
    let mut spans = Spans {
        names: Vec::new(),
        agents: Vec::new(),
        formulas: Vec::new(),
        team: None,
    };
    let mut names = BTreeSet::new();
    for entry in &raw.agents {
        let a = entry.get_ref();
        if !names.insert(a.name.clone()) {
            return Err(
                source.error_at(entry.span(), format!("agent `{}` is defined twice", a.name))
            );
        }
        agents.push(agent(source, a, entry.span())?);
        spans.names.push(a.name.clone());
        spans.agents.push(entry.span());
        spans.formulas.push(a.formula.span());
    }
    let team = match &raw.team {
        None => None,
        Some(t) => {
            spans.team = Some(t.span());
            Some(parse_formula_in(
                source,
                t.span(),
                t.get_ref(),
                "team formula",
            )?)
        }
    };
    let semantics = options.semantics.unwrap_or_else(|| raw.semantics.into());
    Ok((
        Problem {
            agents,
            team,
            semantics,
        },
        spans,
    ))
}

fn agent(source: &Source, a: &RawAgent, span: std::ops::Range<usize>) -> Result<Agent, Located> {
    let what = format!("formula of agent `{}`", a.name);
    let formula: Formula = parse_formula_in(source, a.formula.span(), a.formula.get_ref(), &what)?;
    let states: Vec<(String, BTreeSet<String>)> = a
        .states
        .iter()
        .map(|s| (s.name.clone(), s.labels.iter().cloned().collect()))
        .collect();
    let transitions = a
        .transitions
        .iter()
        .map(|t| t.get_ref())
        .map(|t| (t.from.clone(), t.action.clone(), t.to.clone(), t.weight))
        .collect();
    let initial: Vec<String> = a.initial.iter().map(|s| s.get_ref().clone()).collect();
    let wts = Wts::new(states, &initial, transitions).map_err(|e| {
        let at = wts_error_span(a, &e).unwrap_or(span);
        source.error_at(at, format!("agent `{}`: {e}", a.name))
    })?;
    let mut propositions: BTreeSet<String> = a.propositions.iter().cloned().collect();
    for s in &a.states {
        propositions.extend(s.labels.iter().cloned());
    }
    Ok(Agent {
        name: a.name.clone(),
        wts,
        formula,
        propositions,
    })
}

/// The entry a WTS error is about: the transition with the zero weight or
/// the unknown state, else the `initial` entry naming the unknown state.
fn wts_error_span(a: &RawAgent, e: &WtsError) -> Option<std::ops::Range<usize>> {
    let transition = |hit: &dyn Fn(&RawTransition) -> bool| {
        a.transitions
            .iter()
            .find(|t| hit(t.get_ref()))
            .map(|t| t.span())
    };
    match e {
        WtsError::ZeroWeight { from, to } => {
            transition(&|t| t.weight.is_zero() && &t.from == from && &t.to == to)
        }
        WtsError::UnknownState(name) => {
            transition(&|t| &t.from == name || &t.to == name).or_else(|| {
                a.initial
                    .iter()
                    .find(|s| s.get_ref() == name)
                    .map(|s| s.span())
            })
        }
        _ => None,
    }
}

/// A planning error, located at the entry it concerns where there is one.
fn located(source: &Source, spans: &Spans, e: PlanError) -> Located {
    let span = match &e {
        PlanError::UnknownProposition { who, .. } | PlanError::Translate { who, .. } => {
            formula_span(spans, who)
        }
        PlanError::SharedProposition { second, .. } => spans
            .names
            .iter()
            .position(|n| n == second)
            .map(|i| spans.agents[i].clone()),
        _ => None,
    };
    let message = match &e {
        PlanError::TooManyStates { .. } => {
            format!("{e} (raise --max-states or `max_states` in the file, or simplify the problem)")
        }
        PlanError::TooManyBytes { .. } => format!(
            "{e} (raise --max-memory MIB or `max_memory` in the file, or simplify the problem)"
        ),
        _ => e.to_string(),
    };
    match span {
        Some(span) => source.error_at(span, message),
        None => source.error(message),
    }
}

/// The span of the formula of "agent `NAME`" (by position) or of the team.
fn formula_span(spans: &Spans, who: &str) -> Option<std::ops::Range<usize>> {
    if who == "team" {
        return spans.team.clone();
    }
    let i = spans
        .names
        .iter()
        .position(|n| who == format!("agent `{n}`"))?;
    Some(spans.formulas[i].clone())
}

/// The planner's exploration counts, forwarded to the progress lines: one
/// stage per product, its expanded states counted.
#[derive(Default)]
struct Explored {
    product: String,
    states: usize,
}

impl Progress for Explored {
    fn explored(&mut self, product: &str, states: usize) {
        if product != self.product || states < self.states {
            self.product = product.to_owned();
            self.states = 0;
            progress::stage(&format!("exploring {product}"));
            progress::expect(None, "states");
        }
        progress::advance((states - self.states) as u64);
        self.states = states;
    }
}

//! The report of a timed-plan run: text, summary.json, and timelines of
//! each agent's planned word and of the collective word, which the page
//! shows letter by letter too.

use std::time::Duration;

use mitl::{Formula, Time};
use planning::file::PlanFile;
use planning::{AutomatonStats, Emptiness, Outcome, Plan, Problem, ProductStats, Stats};
use serde_json::{json, Value};

use super::raw::RawScenario;
use crate::input::Source;
use crate::report::figure::FigureError;
use crate::report::junit::Case;
use crate::report::word_timeline::{word_timeline, Word};
use crate::report::{Answer, OutputFile, Report};

/// The report of `outcome`.
pub fn report(
    source: &Source,
    raw: &RawScenario,
    problem: &Problem,
    outcome: &Outcome,
    beta: Time,
    elapsed: Duration,
) -> Report {
    let title = raw.name.clone().unwrap_or_else(|| source.name.clone());
    let mut summary = json!({
        "kind": "timed-plan",
        "name": raw.name,
        "description": raw.description,
        "notes": raw.notes,
        "agents": problem.agents.iter().map(|a| json!({"name": a.name, "formula": a.formula.to_string()})).collect::<Vec<_>>(),
        "team": problem.team.as_ref().map(ToString::to_string),
        "beta": beta.to_string(),
    });
    let (answer, text, stats) = match outcome {
        Outcome::Satisfiable(plan, stats) => {
            plan_summary(&mut summary, problem, plan);
            summary["cost"] = json!(cost(plan, beta).map(|c| c.to_string()));
            (Answer::Positive, plan_text(&title, problem, plan), stats)
        }
        Outcome::Unsatisfiable(why, stats) => {
            let reason = reason(problem, why, stats);
            summary["status"] = json!("unsatisfiable");
            summary["reason"] = json!(reason);
            (
                Answer::Negative,
                format!("{title}\nunsatisfiable: {reason}\n"),
                stats,
            )
        }
    };
    summary["stats"] = stats_json(problem, stats, elapsed);
    let mut report = Report::new(answer, summary, text + &stats_text(stats, elapsed));
    report.facts.use_semantics(problem.semantics);
    report.cases = cases(problem, outcome);
    report
}

/// One test case per agent's task and one for the team's: all met by the
/// plan (re-checked by the monitor), or all failed by its absence.
fn cases(problem: &Problem, outcome: &Outcome) -> Vec<Case> {
    let failure = match outcome {
        Outcome::Satisfiable(..) => None,
        Outcome::Unsatisfiable(..) => Some("no plan meets every task".to_string()),
    };
    let agents = problem
        .agents
        .iter()
        .map(|a| format!("{}: {}", a.name, a.formula));
    let team = problem.team.iter().map(|f| format!("team: {f}"));
    agents
        .chain(team)
        .map(|name| Case::new("tasks", name, failure.clone()))
        .collect()
}

fn plan_summary(summary: &mut Value, problem: &Problem, plan: &Plan) {
    summary["status"] = json!("satisfiable");
    // The library's plan file: exact times and names only, nothing that
    // `to_value` refuses.
    if let Ok(Value::Object(file)) = serde_json::to_value(PlanFile { problem, plan }) {
        for (key, value) in file {
            summary[key.as_str()] = value;
        }
    }
    summary["recheck"] = json!(
        "passed: every run is a run of its WTS, every agent's word satisfies its formula and the collective word (Defs. 5.2-5.3) the team formula, by the monitor"
    );
}

/// The cost `prefix + β · cycle` of `plan` (Problem 5.1), exactly; `None`
/// beyond `i128` (or a numerator beyond `u64`).
fn cost(plan: &Plan, beta: Time) -> Option<Time> {
    let numer = beta.numer().checked_mul(plan.cycle.numer())?;
    let denom = beta.denom().checked_mul(plan.cycle.denom())?;
    let weighted = Time::from_ticks(u64::try_from(numer).ok()?, denom)?;
    plan.prefix.checked_add(&weighted)
}

fn plan_text(title: &str, problem: &Problem, plan: &Plan) -> String {
    let makespan = plan
        .prefix
        .checked_add(&plan.cycle)
        .map_or("?".into(), |t| t.to_string());
    let mut text = format!(
        "{title}\nsatisfiable: makespan {makespan} (prefix {}, cycle {})\n",
        plan.prefix, plan.cycle
    );
    for (a, run) in problem.agents.iter().zip(&plan.runs) {
        let show = |v: &[(mitl::StateId, mitl::Time)]| -> String {
            v.iter()
                .map(|&(s, t)| format!("{}@{t}", a.wts.name(s)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let (prefix, cycle) = run.visits().split_at(run.cycle_start());
        text += &format!("  {}: {} ({})\n", a.name, show(prefix), show(cycle));
    }
    text +=
        "  re-checked: every word satisfies its formula, the collective word the team formula\n";
    text
}

fn reason(problem: &Problem, why: &Emptiness, stats: &Stats) -> String {
    match why {
        Emptiness::Agent { index, name } => {
            let states = stats.local_products.get(*index).map_or(0, |p| p.states);
            format!(
                "no run of agent `{name}`'s WTS satisfies its formula `{}` (its local Büchi WTS has {states} reachable states, none on an accepting cycle)",
                problem.agents[*index].formula
            )
        }
        Emptiness::Team => {
            let states = stats.global_product.map_or(0, |p| p.states);
            let team = problem
                .team
                .as_ref()
                .map_or(String::new(), |f: &Formula| f.to_string());
            format!(
                "every agent can satisfy its own formula, but no combination of runs satisfies the team formula `{team}` (the global Büchi WTS has {states} reachable states, no accepting cycle)"
            )
        }
    }
}

fn automaton_json(a: &AutomatonStats) -> Value {
    json!({"locations": a.locations, "edges": a.edges, "clocks": a.clocks, "acceptance_sets": a.sets})
}

fn product_json(p: &ProductStats) -> Value {
    json!({"states": p.states, "transitions": p.transitions, "live_states": p.live, "reduced_states": p.reduced})
}

fn stats_json(problem: &Problem, stats: &Stats, elapsed: Duration) -> Value {
    let mut agents = serde_json::Map::new();
    for (i, a) in problem.agents.iter().enumerate() {
        agents.insert(
            a.name.clone(),
            json!({
                "automaton": stats.agent_automata.get(i).map(automaton_json),
                "local_product": stats.local_products.get(i).map(product_json),
            }),
        );
    }
    let t = &stats.timings;
    json!({
        "ticks_per_time_unit": stats.scale.to_string(),
        "agents": agents,
        "team_automaton": stats.team_automaton.as_ref().map(automaton_json),
        "global_product": stats.global_product.as_ref().map(|g| json!({"states": g.states, "transitions": g.transitions, "reduced_states": g.reduced})),
        "search_states_expanded": stats.search_expanded,
        "time_s": {
            "translate": t.translate.as_secs_f64(),
            "local_products": t.local.as_secs_f64(),
            "global_product": t.global.as_secs_f64(),
            "search": t.search.as_secs_f64(),
            "recheck": t.recheck.as_secs_f64(),
            "total": elapsed.as_secs_f64(),
        },
    })
}

fn stats_text(stats: &Stats, elapsed: Duration) -> String {
    let locals: Vec<String> = stats
        .local_products
        .iter()
        .map(|p| p.states.to_string())
        .collect();
    let global = stats
        .global_product
        .map_or("not built".to_string(), |g| format!("{} states", g.states));
    format!(
        "  local Büchi WTS states: {}; global Büchi WTS: {global}; {:.2} s\n",
        locals.join(", "),
        elapsed.as_secs_f64()
    )
}

/// A timeline per agent and one of the collective word, of the atoms of the formulas.
pub fn timelines(problem: &Problem, plan: &Plan) -> Result<Vec<OutputFile>, FigureError> {
    let mut files = Vec::new();
    for (a, word) in problem.agents.iter().zip(&plan.words) {
        if let Some(t) = word_timeline(&format!("agent {}", a.name), word, &[&a.formula]) {
            files.push(OutputFile::timeline(
                format!("figures/agent-{}.svg", safe(&a.name)),
                &t,
            )?);
        }
    }
    let mut formulas: Vec<&Formula> = problem.agents.iter().map(|a| &a.formula).collect();
    formulas.extend(problem.team.iter());
    if let Some(t) = word_timeline("collective word", &plan.team_word, &formulas) {
        files.push(OutputFile::timeline("figures/team.svg", &t)?);
    }
    Ok(files)
}

/// Each agent's planned word with its task, and the collective word with
/// the team's, each with the monitor's verdict on it (Problem 5.1), for
/// the page.
pub fn words(problem: &Problem, plan: &Plan) -> Vec<Word> {
    let agents = problem
        .agents
        .iter()
        .zip(&plan.words)
        .map(|(a, w)| (format!("agent {}", a.name), w, &a.formula));
    let team = problem
        .team
        .iter()
        .map(|f| ("collective word".to_string(), &plan.team_word, f));
    agents
        .chain(team)
        .filter_map(|(name, word, f)| {
            let verdict = mitl::check(f, word, problem.semantics)
                .map_or_else(|e| format!("not checked: {e}"), |v| v.name().to_string());
            let verdict = format!("{verdict} ({})", problem.semantics.name());
            Word::new(&name, word, f, &verdict)
        })
        .collect()
}

fn safe(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect()
}

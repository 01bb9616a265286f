//! `summary.json` and the text summary of a coupled-abstraction run.

use abstraction::synthesis::CellRun;
use abstraction::{input_bound, largest_diameter, CellId, Coupling};
use mitl::TimedWord;
use serde_json::{json, Value};

use super::raw::RawScenario;
use super::Outcome;
use crate::input::word_file::word_to_json;
use crate::report::junit::Case;
use crate::report::{Answer, Report};

/// Table 6.1 of the thesis: reachable states of `T_p` at steps 1..=15.
const THESIS_TABLE: [usize; 15] = [
    4, 16, 24, 40, 126, 378, 1074, 2908, 4960, 10822, 20706, 34856, 59082, 69060, 74546,
];

/// The report: exit 0 with verified runs, 1 without runs.
pub(super) fn report(raw: &RawScenario, o: &Outcome<'_>) -> Report {
    let abs = &o.built.abstraction;
    let disc = abs.discretization();
    let c = disc.constants;
    let b = &o.built.bounds;
    let graph = abs.coupling().graph();
    let agents = graph.agents();
    let constants = json!({
        "lambda2": b.lambda2,
        "incidence_norm": b.incidence_norm,
        "K2": b.k2,
        "R_bar": b.r_bar,
        "M": c.m,
        "L1": c.l1,
        "L2": c.l2,
        "L": c.l(),
        "v_max": disc.v_max,
        "lambda": disc.lambda,
        "d_max": disc.d_max,
        "largest_d_max": largest_diameter(&c, disc.lambda, disc.v_max).ok(),
        "dt": disc.dt,
        "dt_interval": [o.built.interval.0, o.built.interval.1],
        "ball_radius": disc.radius(),
        "input_bounds": (0..agents).map(|i| input_bound(disc, graph.neighbours(i).len())).collect::<Vec<_>>(),
    });
    let per_agent: Vec<Value> = (0..agents)
        .map(|i| {
            let (actions, transitions) = o.explored[i];
            json!({
                "agent": i + 1,
                "cells": abs.cells().len(),
                "initial_cell": o.built.initial[i].0,
                "successors_of_initial": abs.successors(i, o.built.initial[i], &neighbours(o, i)).len(),
                "actions_explored": actions,
                "transitions_explored": transitions,
            })
        })
        .collect();
    let table: Vec<Value> = o
        .layers
        .layers
        .iter()
        .skip(1)
        .map(|l| {
            json!({
                "step": l.step,
                "reachable_states": l.states,
                "transitions": l.transitions,
                "seconds": l.seconds,
                "thesis_reachable_states": THESIS_TABLE.get(l.step - 1),
            })
        })
        .collect();
    let s = &o.synthesis;
    let method = match (&s.runs, &s.centralized) {
        (None, _) => "none",
        (Some(_), None) => "selection",
        (Some(_), Some(_)) => "centralized",
    };
    let runs: Option<Vec<Value>> = s.runs.as_ref().map(|(runs, words)| {
        runs.iter()
            .zip(words)
            .enumerate()
            .map(|(i, (r, w))| run_json(i, r, w))
            .collect()
    });
    let verification = o.closed_loop.as_ref().map(|lp| {
        json!({
            "passed": true,
            "steps_simulated": lp.horizon.steps(),
            "samples_per_step": o.samples,
            "max_input": lp.max_input,
            "v_max": disc.v_max,
            "max_landing_miss": lp.max_miss,
            "service_words": lp.service_words.iter().map(word_to_json).collect::<Vec<_>>(),
            "monitor": vec!["satisfied"; agents],
        })
    });
    let summary = json!({
        "kind": "coupled-abstraction",
        "name": raw.name,
        "description": raw.description,
        "agents": agents,
        "edges": graph_edges(o),
        "data_notes": raw.notes,
        "constants": constants,
        "cells": {
            "count": abs.cells().len(),
            "grid": abs.cells().grid_counts(),
            "diameter": abs.cells().diameter(),
            "regions": abs.cells().decomposition().regions().len(),
        },
        "per_agent": per_agent,
        "product": {
            "table": table,
            "stopped_at_step": o.layers.stopped_at,
            "successors_over_limit": o.layers.successors_over_limit.map(|c| c.to_string()),
            "thesis_total_seconds": 1105,
        },
        "synthesis": {
            "method": method,
            "selections": s.selections.iter().map(|x| json!({
                "number": x.number,
                "order": x.order.iter().map(|i| i + 1).collect::<Vec<_>>(),
                "unsatisfiable": x.unsatisfiable.iter().map(|i| i + 1).collect::<Vec<_>>(),
                "inconsistency": x.inconsistency.as_ref().map(|e| json!({
                    "agent": e.agent + 1, "step": e.step, "from": e.from.0, "to": e.to.0,
                    "neighbours": e.neighbours.iter().map(|l| l.0).collect::<Vec<_>>(),
                })),
            })).collect::<Vec<_>>(),
            "centralized_states": s.centralized.as_ref().map(|c| c.buchi_states),
            "seconds_selection": s.timings.0.as_secs_f64(),
            "seconds_centralized": s.timings.1.as_secs_f64(),
            "runs": runs,
        },
        "verification": verification,
        "wall_seconds": o.wall,
    });
    let answer = if s.runs.is_some() {
        Answer::Positive
    } else {
        Answer::Negative
    };
    let mut report = Report::new(answer, summary, text(o, method));
    report.facts.use_semantics(o.semantics);
    report
        .facts
        .seeds
        .insert("synthesis.seed".into(), raw.synthesis.get_ref().seed);
    report.cases = cases(o);
    report
}

/// The synthesis (Algorithm 1's selections, then the centralised product)
/// as one test case, and each agent's task on the closed loop as another.
fn cases(o: &Outcome<'_>) -> Vec<Case> {
    let found = o.synthesis.runs.is_some();
    let mut cases = vec![Case::new(
        "synthesis",
        "a run for every agent",
        (!found).then(|| "no selection and no centralised search found runs".to_string()),
    )];
    for (i, formula) in o.built.formulas.iter().enumerate() {
        let failure = o
            .closed_loop
            .is_none()
            .then(|| "not simulated: no runs".to_string());
        cases.push(Case::new(
            "tasks",
            format!("agent {}: {formula}", i + 1),
            failure,
        ));
    }
    cases
}

fn neighbours(o: &Outcome<'_>, i: usize) -> Vec<CellId> {
    let graph = o.built.abstraction.coupling().graph();
    graph
        .neighbours(i)
        .iter()
        .map(|&j| o.built.initial[j])
        .collect()
}

fn graph_edges(o: &Outcome<'_>) -> Vec<[usize; 2]> {
    let graph = o.built.abstraction.coupling().graph();
    (0..graph.agents())
        .flat_map(|i| {
            graph
                .neighbours(i)
                .iter()
                .filter(move |&&j| j > i)
                .map(move |&j| [i + 1, j + 1])
        })
        .collect()
}

fn run_json(i: usize, r: &CellRun, w: &TimedWord) -> Value {
    json!({
        "agent": i + 1,
        "prefix": r.prefix.iter().map(|l| l.0).collect::<Vec<_>>(),
        "cycle": r.cycle.iter().map(|l| l.0).collect::<Vec<_>>(),
        "word": word_to_json(w),
    })
}

fn text(o: &Outcome<'_>, method: &str) -> String {
    let abs = &o.built.abstraction;
    let disc = abs.discretization();
    let mut t = format!(
        "coupled abstraction: {} agents, {} cells, δt = {:e} in [{:e}, {:e}], ball radius {:.4}\n",
        abs.coupling().graph().agents(),
        abs.cells().len(),
        disc.dt,
        o.built.interval.0,
        o.built.interval.1,
        disc.radius()
    );
    for l in o.layers.layers.iter().skip(1) {
        t += &format!(
            "  step {:>2}: {:>9} reachable product states ({:.3} s)\n",
            l.step, l.states, l.seconds
        );
    }
    if let Some(k) = o.layers.stopped_at {
        let why = match o.layers.successors_over_limit {
            Some(c) => format!("one tuple has {c} successors (counted, not enumerated), more than"),
            None => "the layer exceeds".to_string(),
        };
        t += &format!("  step {k:>2}: {why} the state limit (synthesis.max_product_states or --max-states raises it); exploration stopped\n");
    }
    t += &format!(
        "synthesis: {method} after {} selection(s)\n",
        o.synthesis.selections.len()
    );
    match &o.closed_loop {
        Some(lp) => {
            t += &format!(
                "closed loop: {} steps simulated, every agent in its planned cell, max ‖u‖/v_max = {:.3}, every service word satisfies its formula",
                lp.horizon.steps(),
                lp.max_input.iter().fold(0.0f64, |m, &u| m.max(u)) / disc.v_max
            );
        }
        None => t += "no consistent runs satisfy every formula on the abstraction",
    }
    t
}

//! A finished run and its report: per agent the tube, the tightened sets and
//! what the real trajectory did (checked here against the sets of Problem
//! 4.1, not the tightened ones); the tube design with every constant's
//! source; the solver's statistics; notes where the data disagree.

use control::decentralized::{distance, Trace};
use control::nmpc::SolveStatus;
use control::tube::{BoxSet, Constant, Region, Source as ConstantSource};
use serde_json::{json, Value};

use super::model::Order;
use super::raw::RawThesis;
use super::Scenario;
use crate::report::junit::Case;
use crate::report::{Answer, Report};

/// What the real trajectory of one agent did.
#[derive(Default)]
pub(super) struct AgentMetrics {
    pub(super) final_error: f64,
    pub(super) final_nominal_error: f64,
    pub(super) max_tube_deviation: f64,
    pub(super) max_velocity_deviation: Option<f64>,
    pub(super) min_neighbour_distance: Option<f64>,
    pub(super) max_neighbour_distance: Option<f64>,
    pub(super) max_abs_input: Vec<f64>,
    pub(super) max_disturbance_norm: f64,
    pub(super) state: usize,
    pub(super) velocity: usize,
    pub(super) input: usize,
    pub(super) connectivity: usize,
    pub(super) collision: usize,
    pub(super) tube: usize,
}

impl AgentMetrics {
    fn violations(&self) -> usize {
        self.state + self.velocity + self.input + self.connectivity + self.collision + self.tube
    }
}

/// A finished run.
pub(super) struct Outcome<'a> {
    pub(super) scenario: &'a Scenario,
    pub(super) trace: &'a Trace,
    pub(super) metrics: Vec<AgentMetrics>,
    pub(super) notes: Vec<String>,
    /// The numbers the thesis prints that the run reproduces, and what it
    /// only informs of (`note:` lines, where `notes` are `warning:` lines).
    pub(super) confirmed: Vec<String>,
    wall: f64,
}

pub(super) fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl<'a> Outcome<'a> {
    pub(super) fn new(
        scenario: &'a Scenario,
        trace: &'a Trace,
        thesis: Option<&RawThesis>,
        wall: f64,
    ) -> Outcome<'a> {
        let metrics = (0..scenario.roster.labels.len())
            .map(|i| measure(scenario, trace, i))
            .collect::<Vec<_>>();
        let mut notes = scenario.notes.clone();
        let worst = metrics
            .iter()
            .map(|m| m.max_disturbance_norm)
            .fold(0.0, f64::max);
        if worst > scenario.disturbance_bound * (1.0 + 1e-9) {
            notes.push(format!(
                "the disturbance reached norm {worst:.6}, above the bound delta_tilde = {} the tube is designed for (4.2)",
                scenario.disturbance_bound
            ));
        }
        let mut confirmed = Vec::new();
        if let Some(t) = thesis {
            thesis_notes(scenario, t, &mut notes, &mut confirmed);
        }
        Outcome {
            scenario,
            trace,
            metrics,
            notes,
            confirmed,
            wall,
        }
    }

    pub(super) fn passed(&self) -> bool {
        self.metrics.iter().all(|m| m.violations() == 0)
    }

    pub(super) fn report(&self, description: Option<&str>) -> Report {
        let s = self.scenario;
        let design = &s.designs.used;
        let agents: Vec<Value> = self
            .metrics
            .iter()
            .enumerate()
            .map(|(i, m)| self.agent_json(i, m))
            .collect();
        let summary = json!({
            "kind": "tube-nmpc",
            "name": s.name,
            "description": description,
            "passed": self.passed(),
            "agents": agents,
            "tube_design": {
                "kind": format!("{:?}", design.kind),
                "constants": design.constants.iter().map(constant_json).collect::<Vec<_>>(),
                "computed": s.designs.computed.as_ref().map(|c| c.constants.iter().map(constant_json).collect::<Vec<_>>()),
                "state_set": box_json(&design.state_set),
                "input_set": region_json(&design.input_set),
                "velocity_set": design.velocity_set.as_ref().map(region_json),
            },
            "solver": self.solver_json(),
            "simulation": {
                "sampling": s.team.agents().first().map(|a| a.ocp.data().horizon.step),
                "periods": s.settings.periods,
                "horizon_steps": s.team.agents().first().map(|a| a.ocp.data().horizon.steps),
                "outputs_per_period": s.settings.outputs_per_period,
                "samples": self.trace.times.len(),
                "feedback": format!("{:?}", s.settings.feedback).to_lowercase(),
                "integrator": {"method": "Dormand-Prince 5(4)", "rtol": s.settings.integrator.rtol, "atol": s.settings.integrator.atol},
                "tube_tolerance": s.tolerance,
                "messages": self.trace.messages,
                "wall_time_s": self.wall,
            },
            "data_notes": self.notes.iter().chain(&self.confirmed).collect::<Vec<_>>(),
            "targets_outside_state_set": s.targets_outside.iter().map(|&i| &s.roster.labels[i]).collect::<Vec<_>>(),
        });
        let answer = if self.passed() {
            Answer::Positive
        } else {
            Answer::Negative
        };
        let mut report = Report::new(answer, summary, self.text());
        report.cases = self.cases();
        report.warnings = self.warnings();
        report.notes.clone_from(&self.confirmed);
        report
    }

    /// One test case per robot and constraint family of Problem 4.1 (state,
    /// velocity and input sets, connectivity, collision) and its tube (4.14).
    fn cases(&self) -> Vec<Case> {
        let labels = &self.scenario.roster.labels;
        let mut cases = Vec::new();
        for (label, m) in labels.iter().zip(&self.metrics) {
            let families = [
                ("state set", m.state),
                ("velocity set", m.velocity),
                ("input set", m.input),
                ("connectivity", m.connectivity),
                ("collision", m.collision),
                ("tube", m.tube),
            ];
            for (family, n) in families {
                let failure =
                    (n > 0).then(|| format!("robot {label}: {family}: {n} violating sample(s)"));
                cases.push(Case::new(family, format!("robot {label}"), failure));
            }
        }
        cases
    }

    fn agent_json(&self, i: usize, m: &AgentMetrics) -> Value {
        let s = self.scenario;
        let d = s.design(i);
        let a = &s.team.agents()[i];
        let ocp = a.ocp.data();
        let error_set = (s.order == Order::First).then(|| {
            let minus: Vec<f64> = s.roster.targets[i].iter().map(|x| -x).collect();
            box_json(&d.tightened_state.translated(&minus))
        });
        json!({
            "label": s.roster.labels[i],
            "initial": a.initial,
            "target": s.roster.targets[i],
            "neighbours": s.roster.neighbours[i].iter().map(|&j| s.roster.labels[j].clone()).collect::<Vec<_>>(),
            "tube_radius": d.radius,
            "velocity_tube_radius": d.velocity_radius,
            "tube_design": s.own_designs[i].as_ref().map(|o| json!({
                "constants": o.used.constants.iter().map(constant_json).collect::<Vec<_>>(),
                "computed": o.computed.as_ref().map(|c| c.constants.iter().map(constant_json).collect::<Vec<_>>()),
            })),
            "tightened_state": box_json(&d.tightened_state),
            "tightened_error_set": error_set,
            "tightened_velocity": d.tightened_velocity.as_ref().map(region_json),
            "tightened_input": region_json(&d.tightened_input),
            "dfhocp_state_bounds": ocp.state_bounds.as_ref().map(|b| json!({"lower": b.lower, "upper": b.upper})),
            "dfhocp_input_bounds": {"lower": ocp.input_bounds.lower, "upper": ocp.input_bounds.upper},
            "input_reference": ocp.input_reference,
            "terminal_level": ocp.terminal_level,
            "links": a.links.iter().map(|l| json!({"neighbour": s.roster.labels[l.neighbour], "min_distance": l.min_distance, "max_distance": l.max_distance})).collect::<Vec<_>>(),
            "final_error": m.final_error,
            "final_nominal_error": m.final_nominal_error,
            "max_tube_deviation": m.max_tube_deviation,
            "max_velocity_deviation": m.max_velocity_deviation,
            "min_neighbour_distance": m.min_neighbour_distance,
            "max_neighbour_distance": m.max_neighbour_distance,
            "max_abs_input": m.max_abs_input,
            "max_disturbance_norm": m.max_disturbance_norm,
            "violations": {
                "total": m.violations(),
                "state": m.state,
                "velocity": m.velocity,
                "input": m.input,
                "connectivity": m.connectivity,
                "collision": m.collision,
                "tube": m.tube,
            },
            "solves": self.trace.agents[i].solves.len(),
            "fallbacks": self.trace.agents[i].fallbacks(),
        })
    }

    fn solver_json(&self) -> Value {
        let mut times: Vec<f64> = self
            .trace
            .agents
            .iter()
            .flat_map(|a| a.solves.iter().map(|s| s.solve_time.as_secs_f64() * 1e3))
            .collect();
        times.sort_by(f64::total_cmp);
        let quantile = |q: f64| {
            times
                .get(((times.len() as f64 - 1.0) * q).round() as usize)
                .copied()
        };
        let count = |f: fn(&SolveStatus) -> bool| {
            self.trace
                .agents
                .iter()
                .flat_map(|a| &a.solves)
                .filter(|s| f(&s.status))
                .count()
        };
        json!({
            "solves": times.len(),
            "median_ms": quantile(0.5),
            "p95_ms": quantile(0.95),
            "max_ms": times.last(),
            "fallbacks": self.trace.agents.iter().map(|a| a.fallbacks()).sum::<usize>(),
            "statuses": {
                "converged": count(|s| *s == SolveStatus::Converged),
                "infeasible": count(|s| matches!(s, SolveStatus::Infeasible { .. })),
                "max_iterations": count(|s| *s == SolveStatus::MaxIterations),
                "not_finite": count(|s| *s == SolveStatus::NotFinite),
            },
            "note": "wall-clock times of this run (build profile of the binary); benchmarks: docs/benchmarks.md",
        })
    }

    fn text(&self) -> String {
        let s = self.scenario;
        let d = &s.designs.used;
        let solver = self.solver_json();
        let mut out = format!(
            "{}\n  {} agent(s), {} periods of h = {}, tube radius {:.4}, {} samples, {:.2} s wall\n",
            s.name,
            s.roster.labels.len(),
            s.settings.periods,
            s.team.agents().first().map_or(0.0, |a| a.ocp.data().horizon.step),
            d.radius,
            self.trace.times.len(),
            self.wall
        );
        for (i, m) in self.metrics.iter().enumerate() {
            out += &format!(
                "  agent {}: final ||e|| {:.4}, max ||x - xbar|| {:.4} (radius {:.4}), violations {}, fallbacks {}\n",
                s.roster.labels[i], m.final_error, m.max_tube_deviation, s.design(i).radius, m.violations(), self.trace.agents[i].fallbacks()
            );
        }
        out += &format!(
            "  solver: {} solves, median {:.3} ms, p95 {:.3} ms, max {:.3} ms, {} fallbacks\n",
            solver["solves"],
            solver["median_ms"].as_f64().unwrap_or(f64::NAN),
            solver["p95_ms"].as_f64().unwrap_or(f64::NAN),
            solver["max_ms"].as_f64().unwrap_or(f64::NAN),
            solver["fallbacks"]
        );
        out += if self.passed() {
            "  result: every real trajectory stayed in its tube and satisfied every constraint\n"
        } else {
            "  result: FAILED\n"
        };
        out
    }

    /// The warnings on standard error (never in the text summary): the
    /// targets that cannot be reached (App. E's lies outside (E.3)), then
    /// the data notes but the confirmations, which `summary.json` also
    /// keeps.
    fn warnings(&self) -> Vec<String> {
        let mut warnings = self.unreachable_targets();
        warnings.extend(self.notes.iter().cloned());
        warnings
    }

    /// The targets that cannot be reached, as one warning.
    fn unreachable_targets(&self) -> Vec<String> {
        let s = self.scenario;
        if s.targets_outside.is_empty() {
            return Vec::new();
        }
        let labels: Vec<&str> = s
            .targets_outside
            .iter()
            .map(|&i| s.roster.labels[i].as_str())
            .collect();
        vec![format!(
            "the targets of agents {} lie outside the state set and cannot be reached: the result speaks of the constraints and the tube only (see the data notes)",
            labels.join(", ")
        )]
    }
}

/// The metrics of agent `i`, from the trace.
fn measure(s: &Scenario, trace: &Trace, i: usize) -> AgentMetrics {
    let a = &trace.agents[i];
    let d = s.design(i);
    let p = match s.order {
        Order::First => s.sets.state.dim(),
        Order::Second(p) => p,
    };
    let mut m = AgentMetrics {
        max_abs_input: vec![0.0; s.team.agents()[i].ocp.input_dim()],
        ..AgentMetrics::default()
    };
    let pos = |x: &[f64]| {
        s.roster
            .position
            .iter()
            .map(|&c| x[c])
            .collect::<Vec<f64>>()
    };
    for k in 0..trace.times.len() {
        let (x, xb, u) = (&a.states[k], &a.nominal[k], &a.inputs[k]);
        let dev: Vec<f64> = x.iter().zip(xb).map(|(x, y)| x - y).collect();
        let tube = norm(&dev[..p]);
        m.max_tube_deviation = m.max_tube_deviation.max(tube);
        m.tube += usize::from(tube > d.radius + s.tolerance);
        if let (Some(rv), Order::Second(_)) = (d.velocity_radius, s.order) {
            let v = norm(&dev[p..]);
            m.max_velocity_deviation = Some(m.max_velocity_deviation.unwrap_or(0.0).max(v));
            m.tube += usize::from(v > rv + s.tolerance);
        }
        m.state += usize::from(!s.sets.state.contains(&x[..p], 0.0));
        if let Some(v) = &s.sets.velocity {
            m.velocity += usize::from(!v.contains(&x[p..], 0.0));
        }
        m.input += usize::from(!s.sets.input.contains(u, 0.0));
        for (mx, ui) in m.max_abs_input.iter_mut().zip(u) {
            *mx = mx.max(ui.abs());
        }
        m.max_disturbance_norm = m.max_disturbance_norm.max(norm(&a.disturbances[k]));
        for &j in &s.roster.neighbours[i] {
            let dist = distance(&pos(x), &pos(&trace.agents[j].states[k]));
            m.min_neighbour_distance =
                Some(m.min_neighbour_distance.unwrap_or(f64::INFINITY).min(dist));
            m.max_neighbour_distance = Some(m.max_neighbour_distance.unwrap_or(0.0).max(dist));
            m.connectivity += usize::from(s.roster.connectivity && dist >= s.roster.sensing[i]);
            if let (true, Some(bi), Some(bj)) =
                (s.roster.collision, s.roster.bodies[i], s.roster.bodies[j])
            {
                m.collision += usize::from(dist <= bi + bj);
            }
        }
    }
    let (x, xb) = (a.states.last(), a.nominal.last());
    let err = |x: Option<&Vec<f64>>| {
        x.map_or(f64::NAN, |x| {
            norm(
                &x.iter()
                    .zip(&s.roster.targets[i])
                    .map(|(a, b)| a - b)
                    .collect::<Vec<_>>(),
            )
        })
    };
    m.final_error = err(x);
    m.final_nominal_error = err(xb);
    m
}

/// Notes where the numbers the thesis prints differ from the computed ones,
/// and confirms those they equal.
fn thesis_notes(s: &Scenario, t: &RawThesis, notes: &mut Vec<String>, confirmed: &mut Vec<String>) {
    let d = &s.designs.used;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
    if let Some(r) = t.tube_radius {
        if close(r, d.radius) {
            confirmed.push(format!(
                "thesis tube radius {r}: reproduced from the given constants"
            ));
        } else {
            notes.push(format!(
                "thesis tube radius {r}, but the design gives {:.6}",
                d.radius
            ));
        }
    }
    if let (Some([lo, hi]), Region::Box(b)) = (t.tightened_input, &d.tightened_input) {
        let ok = b.lo.iter().all(|&l| close(l, lo)) && b.hi.iter().all(|&h| close(h, hi));
        if ok {
            confirmed.push(format!(
                "thesis tightened input set [{lo}, {hi}]: reproduced"
            ));
        } else {
            notes.push(format!(
                "thesis tightened input set [{lo}, {hi}], but the design gives {:?} .. {:?}",
                b.lo, b.hi
            ));
        }
        if let Some(Region::Box(c)) = s.designs.computed.as_ref().map(|c| &c.tightened_input) {
            // Information, not a discrepancy: a `note:` line.
            confirmed.push(format!("with every constant computed the tightened input set is [{:.4}, {:.4}] per component", c.lo[0], c.hi[0]));
        }
    }
    for (i, printed) in t
        .tightened_error_sets
        .iter()
        .flatten()
        .enumerate()
        .take(s.roster.labels.len())
    {
        let minus: Vec<f64> = s.roster.targets[i].iter().map(|x| -x).collect();
        let ours = s.design(i).tightened_state.translated(&minus);
        for (c, [lo, hi]) in printed.iter().enumerate().take(ours.dim()) {
            if !close(*lo, ours.lo[c]) || !close(*hi, ours.hi[c]) {
                notes.push(format!(
                    "agent {}: the thesis prints {lo} <= e_{} <= {hi} in the tightened error set, but W tightened by the tube and shifted by -x_d gives [{:.4}, {:.4}]",
                    s.roster.labels[i], c + 1, ours.lo[c], ours.hi[c]
                ));
            }
        }
    }
}

fn constant_json(c: &Constant) -> Value {
    match &c.source {
        ConstantSource::Given => {
            json!({"symbol": c.id.symbol(), "value": c.value, "source": "given"})
        }
        ConstantSource::Computed { method } => {
            json!({"symbol": c.id.symbol(), "value": c.value, "source": "computed", "method": method})
        }
    }
}

pub(super) fn box_json(b: &BoxSet) -> Value {
    json!({"lower": b.lo, "upper": b.hi})
}

pub(super) fn region_json(r: &Region) -> Value {
    match r {
        Region::Box(b) => box_json(b),
        Region::Ball { dim, radius } => json!({"ball": {"dim": dim, "radius": radius}}),
    }
}

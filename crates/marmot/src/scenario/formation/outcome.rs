//! A finished (or stopped) run and its report: `summary.json` (the problem,
//! what verification found, how the integrator fared) and the text summary.

use control::formation::graph::distance;
use control::formation::verify::{EdgeCheck, Verification};
use control::formation::{EdgeSpec, Formation, Integrator, Trace};
use dynamics::rigid_body::STATE_LEN;
use dynamics::RigidBody;
use serde_json::{json, Value};

use super::graph::edge_list_short;
use super::Scenario;
use crate::report::junit::Case;
use crate::report::{Answer, Report};

/// A finished (or stopped) run with its verification.
pub(super) struct Outcome<'a> {
    pub(super) scenario: &'a Scenario,
    pub(super) formation: &'a Formation,
    pub(super) trace: &'a Trace,
    pub(super) check: &'a Verification,
    pub(super) stopped: Option<String>,
    pub(super) wall: f64,
}

/// Non-neighbour pairs are compared only up to this many agents (`O(N²)` per sample).
const PAIRS_UP_TO: usize = 200;

impl Outcome<'_> {
    fn passed(&self) -> bool {
        self.stopped.is_none() && self.check.envelope_violations() == 0
    }

    /// The edges, 1-based as in the file.
    pub(super) fn pairs(&self) -> Vec<[usize; 2]> {
        self.scenario
            .problem
            .graph
            .edges()
            .iter()
            .map(|e| [e[0] + 1, e[1] + 1])
            .collect()
    }

    /// The summary, the text and the verdict (files are added by the caller).
    pub(super) fn report(&self, description: Option<&str>) -> Report {
        let closest = self.closest_non_neighbours();
        let mut summary = self.problem_json(description);
        for part in [self.verification_json(closest), self.run_json()] {
            if let (Some(all), Value::Object(more)) = (summary.as_object_mut(), part) {
                all.extend(more);
            }
        }
        let answer = if self.passed() {
            Answer::Positive
        } else {
            Answer::Negative
        };
        let mut report = Report::new(answer, summary, self.text(closest));
        report.cases = self.cases();
        // The Section 3.6 data inconsistencies (docs/formation.md).
        report.warnings.clone_from(&self.scenario.notes);
        report
    }

    /// One test case per guarantee of Theorem 3.1 that [`Outcome::passed`]
    /// requires ((3.10)-(3.11) envelopes, (3.8) collision and connectivity,
    /// bounded signals), and one for the simulation reaching its end.
    fn cases(&self) -> Vec<Case> {
        let c = self.check;
        let first = c.first_violation.as_deref().unwrap_or("-");
        let counted =
            |n: usize| (n > 0).then(|| format!("{n} violating sample(s); first: {first}"));
        vec![
            Case::new(
                "envelopes",
                "distance errors (3.10)",
                counted(c.distance_violations),
            ),
            Case::new(
                "envelopes",
                "orientation errors (3.11)",
                counted(c.orientation_violations),
            ),
            Case::new(
                "constraints",
                "collision and connectivity (3.8)",
                counted(c.bound_violations),
            ),
            Case::new("constraints", "bounded signals", counted(c.unbounded)),
            Case::new("simulation", "reached the end", self.stopped.clone()),
        ]
    }

    /// What was simulated: the team, the graph, the constants, the plant.
    fn problem_json(&self, description: Option<&str>) -> Value {
        let problem = &self.scenario.problem;
        let per_edge = |f: fn(&EdgeSpec) -> f64| problem.edges.iter().map(f).collect::<Vec<_>>();
        json!({
            "kind": "formation",
            "name": self.scenario.name,
            "description": description,
            "agents": problem.initial.len(),
            "edges": self.pairs(),
            "incidence": (problem.initial.len() <= 10).then(|| problem.graph.incidence()),
            "d_des": per_edge(|s| s.d_des),
            "d_col": per_edge(|s| s.d_col),
            "d_con": per_edge(|s| s.d_con),
            "C_col": per_edge(|s| s.c_col),
            "C_con": per_edge(|s| s.c_con),
            "gamma": problem.gains,
            "plant": self.scenario.bodies.iter().map(body_json).collect::<Vec<_>>(),
            "data_notes": self.scenario.notes,
        })
    }

    /// What [`control::formation::verify()`] found, with margins and final errors.
    fn verification_json(&self, closest: Option<([usize; 2], f64)>) -> Value {
        let c = self.check;
        let specs = &self.scenario.problem.edges;
        let min =
            |f: fn(&EdgeCheck) -> f64| finite(c.edges.iter().map(f).fold(f64::INFINITY, f64::min));
        let bands = c
            .edges
            .iter()
            .zip(specs)
            .map(|(e, s)| [-s.c_col * e.final_rho_p, s.c_con * e.final_rho_p]);
        let margins = c.edges.iter().map(|e| json!({"distance": finite(e.distance_margin), "orientation": finite(e.orientation_margin)}));
        json!({
            "passed": self.passed(),
            "samples": c.samples,
            "envelope_violations": c.envelope_violations(),
            "violations": {
                "distance_envelope": c.distance_violations,
                "orientation_envelope": c.orientation_violations,
                "collision_connectivity": c.bound_violations,
                "unbounded": c.unbounded,
                "velocity_envelope": c.velocity_violations,
            },
            "first_violation": c.first_violation,
            "min_envelope_margin": finite(c.min_envelope_margin()),
            "envelope_margins": margins.collect::<Vec<_>>(),
            "min_velocity_margin": finite(c.agents.iter().map(|a| a.velocity_margin).fold(f64::INFINITY, f64::min)),
            "min_edge_distance": min(|e| e.min_distance),
            "max_edge_distance": finite(c.edges.iter().map(|e| e.max_distance).fold(0.0, f64::max)),
            "final_distance": c.edges.iter().map(|e| e.final_distance).collect::<Vec<_>>(),
            "final_distance_error": c.edges.iter().map(|e| e.final_distance_error).collect::<Vec<_>>(),
            "final_orientation_error": c.edges.iter().map(|e| e.final_orientation_error).collect::<Vec<_>>(),
            "final_rho_p_band": bands.collect::<Vec<_>>(),
            "final_rho_q": c.edges.iter().map(|e| e.final_rho_q).collect::<Vec<_>>(),
            "max_abs_input": c.agents.iter().map(|a| a.max_abs_input).collect::<Vec<_>>(),
            "max_abs_state": c.max_abs_state,
            "closest_non_neighbours": closest.map(|(pair, d)| json!({"agents": pair, "distance": d})),
        })
    }

    /// How the run went: the integrator's statistics and the time taken.
    fn run_json(&self) -> Value {
        let stats = self.trace.stats;
        let (method, rtol, atol, stepping) = match &self.scenario.solver {
            Integrator::Explicit(s) => ("Dormand-Prince 5(4)", s.rtol, s.atol, s.stepping),
            Integrator::LinearlyImplicit { solver: s, .. } => {
                ("Rosenbrock-W ROS34PW2", s.rtol, s.atol, s.stepping)
            }
        };
        json!({
            "stopped": self.stopped,
            "integrator": {
                "method": method,
                "rtol": rtol,
                "atol": atol,
                "stepping": format!("{stepping:?}").to_lowercase(),
                "jacobians": stats.jacobians,
                "factorizations": stats.factorizations,
                "accepted_steps": stats.accepted,
                "rejected_steps": stats.rejected,
                "rhs_evaluations": stats.rhs_evaluations,
                "smallest_step": stats.smallest_step,
                "largest_step": stats.largest_step,
            },
            "simulated_time": self.trace.times.last().copied().unwrap_or(0.0),
            "wall_time_s": self.wall,
        })
    }

    /// The closest pair of agents that are not neighbours, over all samples:
    /// Theorem 3.1 says nothing about them (Remark 3.6).
    fn closest_non_neighbours(&self) -> Option<([usize; 2], f64)> {
        let n = self.scenario.problem.initial.len();
        if n > PAIRS_UP_TO {
            return None;
        }
        let edges = self.scenario.problem.graph.edges();
        let adjacent = |i: usize, j: usize| {
            edges
                .iter()
                .any(|e| (e[0] == i && e[1] == j) || (e[0] == j && e[1] == i))
        };
        let mut best: Option<([usize; 2], f64)> = None;
        for i in 0..n {
            for j in i + 1..n {
                if adjacent(i, j) {
                    continue;
                }
                for x in &self.trace.states {
                    let d = distance(position(x, i), position(x, j));
                    if best.is_none_or(|(_, b)| d < b) {
                        best = Some(([i + 1, j + 1], d));
                    }
                }
            }
        }
        best
    }

    fn text(&self, closest: Option<([usize; 2], f64)>) -> String {
        let c = self.check;
        let s = self.trace.stats;
        let simulated = self.trace.times.last().copied().unwrap_or(0.0);
        let mut out = format!(
            "{}\n  {} agents, {} edges {}\n  simulated {simulated} s in {:.2} s wall",
            self.scenario.name,
            self.scenario.problem.initial.len(),
            self.pairs().len(),
            edge_list_short(self.scenario.problem.graph.edges()),
            self.wall,
        );
        if self.stopped.is_none() {
            out += &format!(
                " ({} steps, {} rejected, step {:.1e}..{:.1e} s)",
                s.accepted, s.rejected, s.smallest_step, s.largest_step
            );
        }
        out.push('\n');
        if let Some(stop) = &self.stopped {
            out += &format!("  {stop}\n");
        }
        out += &format!(
            "  envelope violations: {} (distance {}, orientation {}, collision/connectivity {}, unbounded {}); velocity envelope violations {}\n",
            c.envelope_violations(), c.distance_violations, c.orientation_violations, c.bound_violations, c.unbounded, c.velocity_violations
        );
        if let Some(first) = &c.first_violation {
            out += &format!("  first violation: {first}\n");
        }
        let (lo, hi) = (
            c.edges
                .iter()
                .map(|e| e.min_distance)
                .fold(f64::INFINITY, f64::min),
            c.edges.iter().map(|e| e.max_distance).fold(0.0, f64::max),
        );
        out += &format!(
            "  min envelope margin {:.4}; edge distances in [{lo:.4}, {hi:.4}]\n",
            c.min_envelope_margin()
        );
        for (pair, e) in self.pairs().iter().zip(&c.edges).take(10) {
            let q = e
                .final_orientation_error
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            out += &format!(
                "  edge {{{}, {}}}: final distance {:.5} (e^p = {:+.2e}), max |e^q| = {:.2e}, margins {:.3} / {:.3}\n",
                pair[0], pair[1], e.final_distance, e.final_distance_error, q, e.distance_margin, e.orientation_margin
            );
        }
        if let Some(([i, j], d)) = closest {
            let touch = self.scenario.radii[i - 1] + self.scenario.radii[j - 1];
            let verdict = if d <= touch {
                "they collide (Theorem 3.1 covers neighbours only, Remark 3.6)"
            } else {
                "no contact"
            };
            out += &format!("  closest non-neighbours: agents {i} and {j} at {d:.4} (r_i + r_j = {touch}): {verdict}\n");
        }
        out += if self.passed() {
            "  result: the envelopes of Theorem 3.1 held at every sample\n"
        } else {
            "  result: FAILED\n"
        };
        out
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn body_json(b: &RigidBody) -> Value {
    let d = b.disturbance();
    json!({"mass": b.mass(), "inertia": b.inertia(), "A": d.amplitude, "omega_c": d.frequency, "a1": d.a1, "a2": d.a2})
}

/// Agent `i`'s position in the stacked state `x`.
pub(super) fn position(x: &[f64], i: usize) -> [f64; 3] {
    [x[STATE_LEN * i], x[STATE_LEN * i + 1], x[STATE_LEN * i + 2]]
}

//! The claims of Theorem 3.1, checked on a sampled run independently of the
//! controller: every quantity is recomputed here from the raw positions and
//! angles of the trace and the problem's raw parameters ([`EdgeSpec`]),
//! without calling the controller's error, performance or law functions.
//!
//! At every sample and edge `k = {ℓ, m}`:
//! `−C_col ρ^p(t) < ‖p_ℓ − p_m‖² − d²_des < C_con ρ^p(t)`,
//! `|q_m − q_ℓ − q_des|_n < ρ^q(t)` for `n = 1, 2, 3`, and
//! `d_col < ‖p_ℓ − p_m‖ < d_con`; every state and input is finite and below
//! `bound` in magnitude. The velocity envelopes `|e^v_{i_m}| < ρ^v_{i_m}` are
//! checked too, on the recorded velocity errors (a diagnostic: Theorem 3.1
//! proves their boundedness through the transformed errors).
//!
//! Margins are relative: `1 − ξ/C_con` or `1 + ξ/C_col` (whichever is
//! smaller) for distances, `1 − |ξ|` for orientations and velocities, where
//! `ξ` is the error divided by its performance function: 1 at zero error,
//! 0 when the envelope is touched, negative outside.

use super::closed_loop::Trace;
use super::spec::EdgeSpec;
use super::ExpDecay;

/// Per-edge results.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EdgeCheck {
    /// The smallest distance seen.
    pub min_distance: f64,
    /// The largest distance seen.
    pub max_distance: f64,
    /// The smallest relative distance-envelope margin.
    pub distance_margin: f64,
    /// The smallest relative orientation-envelope margin.
    pub orientation_margin: f64,
    /// The distance at the last sample.
    pub final_distance: f64,
    /// `e^p = ‖p_ℓ − p_m‖² − d²_des` at the last sample, m².
    pub final_distance_error: f64,
    /// `e^q = q_m − q_ℓ − q_des` at the last sample, rad.
    pub final_orientation_error: [f64; 3],
    /// `ρ^p` at the last sample.
    pub final_rho_p: f64,
    /// `ρ^q` at the last sample.
    pub final_rho_q: f64,
}

/// Per-agent results.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentCheck {
    /// `max_t |u_{i_m}(t)|` per component.
    pub max_abs_input: [f64; 6],
    /// The smallest relative velocity-envelope margin.
    pub velocity_margin: f64,
}

/// What [`verify`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Verification {
    /// Samples checked.
    pub samples: usize,
    /// Distance-envelope violations (3.11a), counted per sample and edge.
    pub distance_violations: usize,
    /// Orientation-envelope violations (3.11b), per sample, edge and component.
    pub orientation_violations: usize,
    /// Edge distances outside `(d_col, d_con)`, per sample and edge.
    pub bound_violations: usize,
    /// Non-finite or larger-than-`bound` states or inputs, per sample.
    pub unbounded: usize,
    /// Velocity-envelope violations, per sample, agent and component.
    pub velocity_violations: usize,
    /// The first violation, described.
    pub first_violation: Option<String>,
    /// Per edge, in the edge numbering.
    pub edges: Vec<EdgeCheck>,
    /// Per agent.
    pub agents: Vec<AgentCheck>,
    /// `max_t` of `|x|` over the stacked state.
    pub max_abs_state: f64,
}

impl Verification {
    /// All violations of Theorem 3.1's claims (distance and orientation
    /// envelopes, collision/connectivity bounds, boundedness).
    pub fn envelope_violations(&self) -> usize {
        self.distance_violations
            + self.orientation_violations
            + self.bound_violations
            + self.unbounded
    }

    /// The smallest relative distance or orientation margin over all edges.
    pub fn min_envelope_margin(&self) -> f64 {
        self.edges
            .iter()
            .map(|e| e.distance_margin.min(e.orientation_margin))
            .fold(f64::INFINITY, f64::min)
    }

    fn note(&mut self, what: impl FnOnce() -> String) {
        if self.first_violation.is_none() {
            self.first_violation = Some(what());
        }
    }
}

/// Checks a trace against the envelopes of `specs` on `edges` (`[ℓ, m]`,
/// 0-based), the velocity envelopes `rho_v` (per agent), and `bound`.
pub fn verify(
    edges: &[[usize; 2]],
    specs: &[EdgeSpec],
    rho_v: &[[ExpDecay; 6]],
    trace: &Trace,
    bound: f64,
) -> Verification {
    let mut v = Verification {
        samples: trace.times.len(),
        edges: vec![
            EdgeCheck {
                min_distance: f64::INFINITY,
                distance_margin: f64::INFINITY,
                orientation_margin: f64::INFINITY,
                ..EdgeCheck::default()
            };
            edges.len()
        ],
        agents: vec![
            AgentCheck {
                velocity_margin: f64::INFINITY,
                ..AgentCheck::default()
            };
            rho_v.len()
        ],
        ..Verification::default()
    };
    for (s, &t) in trace.times.iter().enumerate() {
        let x = &trace.states[s];
        for (k, (&[l, m], spec)) in edges.iter().zip(specs).enumerate() {
            check_edge(
                &mut v,
                k,
                spec,
                t,
                &x[12 * l..12 * l + 6],
                &x[12 * m..12 * m + 6],
                [l, m],
            );
        }
        check_agents(
            &mut v,
            rho_v,
            t,
            &trace.inputs[s],
            &trace.velocity_errors[s],
        );
        check_bounded(&mut v, t, x, &trace.inputs[s], bound);
    }
    v
}

fn check_edge(
    v: &mut Verification,
    k: usize,
    s: &EdgeSpec,
    t: f64,
    a: &[f64],
    b: &[f64],
    ends: [usize; 2],
) {
    let label = || format!("edge {{{}, {}}} at t = {t:.4}", ends[0] + 1, ends[1] + 1);
    let squared: f64 = (0..3).map(|c| (a[c] - b[c]).powi(2)).sum();
    let distance = squared.sqrt();
    let floor = s.rho_p_inf / s.c_col.max(s.c_con);
    let rho_p = (1.0 - floor) * (-s.l_p * t).exp() + floor;
    let xi = (squared - s.d_des * s.d_des) / rho_p;
    let p_margin = (1.0 + xi / s.c_col).min(1.0 - xi / s.c_con);
    let rho_q = (s.rho_q0 - s.rho_q_inf) * (-s.l_q * t).exp() + s.rho_q_inf;
    let e_q: [f64; 3] = std::array::from_fn(|c| b[3 + c] - a[3 + c] - s.q_des[c]);
    let e = &mut v.edges[k];
    e.min_distance = e.min_distance.min(distance);
    e.max_distance = e.max_distance.max(distance);
    e.distance_margin = e.distance_margin.min(p_margin);
    e.final_distance = distance;
    e.final_distance_error = squared - s.d_des * s.d_des;
    e.final_orientation_error = e_q;
    e.final_rho_p = rho_p;
    e.final_rho_q = rho_q;
    if !positive(p_margin) {
        v.distance_violations += 1;
        v.note(|| {
            format!(
                "{}: e^p = {:.6} outside (-{:.6}, {:.6})",
                label(),
                xi * rho_p,
                s.c_col * rho_p,
                s.c_con * rho_p
            )
        });
    }
    if !(s.d_col < distance && distance < s.d_con) {
        v.bound_violations += 1;
        v.note(|| {
            format!(
                "{}: distance {distance:.6} outside ({}, {})",
                label(),
                s.d_col,
                s.d_con
            )
        });
    }
    for (n, &err) in e_q.iter().enumerate() {
        let margin = 1.0 - err.abs() / rho_q;
        let e = &mut v.edges[k];
        e.orientation_margin = e.orientation_margin.min(margin);
        if !positive(margin) {
            v.orientation_violations += 1;
            v.note(|| format!("{}: e^q_{} = {err:.6} outside ±{rho_q:.6}", label(), n + 1));
        }
    }
}

fn check_agents(
    v: &mut Verification,
    rho_v: &[[ExpDecay; 6]],
    t: f64,
    inputs: &[[f64; 6]],
    errors: &[[f64; 6]],
) {
    for (i, rho) in rho_v.iter().enumerate() {
        for m in 0..6 {
            let r = &rho[m];
            let bound = (r.rho0 - r.rho_inf) * (-r.rate * t).exp() + r.rho_inf;
            let margin = 1.0 - errors[i][m].abs() / bound;
            let a = &mut v.agents[i];
            a.max_abs_input[m] = a.max_abs_input[m].max(inputs[i][m].abs());
            a.velocity_margin = a.velocity_margin.min(margin);
            if !positive(margin) {
                v.velocity_violations += 1;
            }
        }
    }
}

fn check_bounded(v: &mut Verification, t: f64, x: &[f64], inputs: &[[f64; 6]], bound: f64) {
    let biggest = x
        .iter()
        .chain(inputs.iter().flatten())
        .fold(0.0f64, |acc, y| {
            if y.is_finite() {
                acc.max(y.abs())
            } else {
                f64::INFINITY
            }
        });
    v.max_abs_state = v
        .max_abs_state
        .max(x.iter().fold(0.0f64, |acc, y| acc.max(y.abs())));
    if !(biggest.is_finite() && biggest <= bound) {
        v.unbounded += 1;
        v.note(|| {
            format!("t = {t:.4}: a state or input of magnitude {biggest:e} exceeds {bound:e}")
        });
    }
}

/// `x > 0`, false for NaN.
fn positive(x: f64) -> bool {
    x > 0.0
}

//! The independent check run after every solve: re-simulate the returned
//! inputs with the reference integrator [`dynamics::rk4_step`] (not the
//! solver's own buffers) and measure every constraint of (4.17c)-(4.17d) in
//! its natural units — the input and state boxes in their units, distances to
//! neighbours in length (`d_min − ‖p − q‖`, `‖p − q‖ − d_max`), the terminal
//! set as `‖x_N − x_d‖²_P − level`. A solve is reported converged only when
//! this check passes; the solver's own convergence flag is not trusted.
//!
//! The re-simulation allocates (inside `rk4_step`); it runs once per solve,
//! after the iteration loop.

use dynamics::{rk4_step, Model};

use super::constraint::{weighted_deviation, ConstraintId};
use super::problem::Problem;

/// The largest violation found and the constraint it belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Violation {
    /// `max(0, worst violation)`; `+∞` if the simulation is not finite.
    pub max: f64,
    /// The constraint with the largest violation (`None` when nothing is violated).
    pub worst: Option<ConstraintId>,
}

impl Violation {
    fn record(&mut self, amount: f64, id: ConstraintId) {
        if amount > self.max || (amount.is_nan() && self.max.is_finite()) {
            self.max = if amount.is_nan() {
                f64::INFINITY
            } else {
                amount
            };
            self.worst = Some(id);
        }
    }
}

/// Simulates `inputs` from `problem.x0` with [`rk4_step`], writing the
/// states `x_0, …, x_N` into `states`, and returns the worst violation.
pub fn check<M: Model>(problem: &Problem<'_, M>, inputs: &[f64], states: &mut [f64]) -> Violation {
    let ocp = problem.ocp;
    let d = &ocp.data;
    let (n, m, hz) = (ocp.n, ocp.m, d.horizon);
    let mut v = Violation {
        max: 0.0,
        worst: None,
    };
    for k in 0..hz.steps {
        for j in 0..m {
            let uj = inputs[k * m + j];
            v.record(
                d.input_bounds.lower[j] - uj,
                ConstraintId::InputLower {
                    stage: k,
                    component: j,
                },
            );
            v.record(
                uj - d.input_bounds.upper[j],
                ConstraintId::InputUpper {
                    stage: k,
                    component: j,
                },
            );
        }
    }
    states[..n].copy_from_slice(problem.x0);
    let dt = hz.step / hz.substeps as f64;
    for k in 0..hz.steps {
        let (done, rest) = states.split_at_mut((k + 1) * n);
        let next = &mut rest[..n];
        next.copy_from_slice(&done[k * n..]);
        for s in 0..hz.substeps {
            let t = problem.t0 + k as f64 * hz.step + s as f64 * dt;
            rk4_step(problem.model, t, dt, next, &inputs[k * m..(k + 1) * m]);
        }
    }
    let dim = d.position.len();
    for k in 1..=hz.steps {
        let x = &states[k * n..(k + 1) * n];
        if let Some(b) = &d.state_bounds {
            for j in 0..n {
                v.record(
                    b.lower[j] - x[j],
                    ConstraintId::StateLower {
                        stage: k,
                        component: j,
                    },
                );
                v.record(
                    x[j] - b.upper[j],
                    ConstraintId::StateUpper {
                        stage: k,
                        component: j,
                    },
                );
            }
        }
        for (i, nb) in problem.neighbours.iter().enumerate() {
            let Some(q) = nb.positions.get(k * dim..(k + 1) * dim) else {
                continue;
            };
            let dist = d
                .position
                .iter()
                .zip(q)
                .map(|(&c, &qc)| (x[c] - qc).powi(2))
                .sum::<f64>()
                .sqrt();
            if let Some(dmin) = nb.min_distance {
                v.record(
                    dmin - dist,
                    ConstraintId::Collision {
                        stage: k,
                        neighbour: i,
                    },
                );
            }
            if let Some(dmax) = nb.max_distance {
                v.record(
                    dist - dmax,
                    ConstraintId::Connectivity {
                        stage: k,
                        neighbour: i,
                    },
                );
            }
        }
    }
    if let Some(level) = d.terminal_level {
        let xn = &states[hz.steps * n..];
        v.record(
            weighted_deviation(&d.p, xn, &d.target) - level,
            ConstraintId::Terminal,
        );
    }
    v
}

/// The cost (4.17a) of `inputs` along `states` (as written by [`check`]).
pub fn cost<M>(problem: &Problem<'_, M>, inputs: &[f64], states: &[f64]) -> f64 {
    let ocp = problem.ocp;
    let d = &ocp.data;
    let (n, m, steps) = (ocp.n, ocp.m, d.horizon.steps);
    let stages: f64 = (0..steps)
        .map(|k| {
            weighted_deviation(&d.q, &states[k * n..(k + 1) * n], &d.target)
                + weighted_deviation(&d.r, &inputs[k * m..(k + 1) * m], &d.input_reference)
        })
        .sum();
    stages + weighted_deviation(&d.p, &states[steps * n..], &d.target)
}

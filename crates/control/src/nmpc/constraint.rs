//! The general inequality constraints of (4.17c)-(4.17d) at one prediction
//! instant, written `g(x_k) ≤ 0` for the augmented Lagrangian, with their
//! gradients, and the names the solve status reports them by.
//!
//! Smooth forms: state box `lb − x_j`, `x_j − ub`; collision
//! `d_min − ‖p − q_k‖` and connectivity `‖p − q_k‖ − d_max` (4.16), in
//! length by default ([`DistanceForm`]); terminal
//! `‖x_N − x_d‖²_P − level`. Multipliers live in fixed slots per instant
//! (`2n` box slots, two per neighbour of capacity, one terminal slot) so that
//! shifting a solution by one period shifts its multipliers with it.

use std::fmt;

use super::problem::{Dfhocp, Neighbour};

/// A named constraint of the DFHOCP, as reported by the violation check.
/// Stages count sampling instants from the current time (`k = 0`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstraintId {
    /// `u_k[component] ≥ lower`.
    InputLower {
        /// Instant `k`.
        stage: usize,
        /// Input component.
        component: usize,
    },
    /// `u_k[component] ≤ upper`.
    InputUpper {
        /// Instant `k`.
        stage: usize,
        /// Input component.
        component: usize,
    },
    /// `x_k[component] ≥ lower`.
    StateLower {
        /// Instant `k`.
        stage: usize,
        /// State component.
        component: usize,
    },
    /// `x_k[component] ≤ upper`.
    StateUpper {
        /// Instant `k`.
        stage: usize,
        /// State component.
        component: usize,
    },
    /// `‖p_k − q_k‖ ≥ min_distance` against a neighbour.
    Collision {
        /// Instant `k`.
        stage: usize,
        /// Index into the problem's neighbour list.
        neighbour: usize,
    },
    /// `‖p_k − q_k‖ ≤ max_distance` against a neighbour.
    Connectivity {
        /// Instant `k`.
        stage: usize,
        /// Index into the problem's neighbour list.
        neighbour: usize,
    },
    /// `‖x_N − x_d‖²_P ≤ level` (4.17d).
    Terminal,
}

impl fmt::Display for ConstraintId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::InputLower { stage, component } => {
                write!(f, "lower bound of input {component} at step {stage}")
            }
            Self::InputUpper { stage, component } => {
                write!(f, "upper bound of input {component} at step {stage}")
            }
            Self::StateLower { stage, component } => {
                write!(f, "lower bound of state {component} at step {stage}")
            }
            Self::StateUpper { stage, component } => {
                write!(f, "upper bound of state {component} at step {stage}")
            }
            Self::Collision { stage, neighbour } => {
                write!(f, "collision with neighbour {neighbour} at step {stage}")
            }
            Self::Connectivity { stage, neighbour } => {
                write!(f, "connectivity with neighbour {neighbour} at step {stage}")
            }
            Self::Terminal => write!(f, "terminal set"),
        }
    }
}

/// How the augmented Lagrangian writes the distance constraints (4.16)
/// (measured in `docs/nmpc.md`, "Active distance constraints").
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DistanceForm {
    /// In length: `d_min − ‖p − q‖ ≤ 0`, `‖p − q‖ − d_max ≤ 0`. Its
    /// penalty is quadratic in the distance and its gradient has unit
    /// length, wherever `p` is.
    Length,
    /// Squared: `d_min² − ‖p − q‖² ≤ 0`, `‖p − q‖² − d_max² ≤ 0` (the form
    /// before issue 15). Its penalty is quartic in the distance, and the
    /// collision gradient vanishes at the neighbour's centre.
    Squared,
}

/// How the gradient of one constraint with respect to `x_k` looks.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Gradient<'a> {
    /// `sign · e_index`.
    Coordinate { index: usize, sign: f64 },
    /// [`DistanceForm::Length`]: `sign · (p − q)/r` on the position
    /// components, `r = ‖p − q‖` (at `r = 0`, where the distance has no
    /// gradient, `sign` along the first position component).
    Distance { q: &'a [f64], r: f64, sign: f64 },
    /// [`DistanceForm::Squared`]: `sign · 2 (p − q)` on the position components.
    SquaredDistance { q: &'a [f64], sign: f64 },
    /// `2 P (x − x_d)`.
    Terminal,
}

/// Slots per instant for a cache that holds up to `capacity` neighbours.
pub(crate) fn slots_per_stage(n: usize, capacity: usize) -> usize {
    2 * n + 2 * capacity + 1
}

/// The predicted position of a neighbour at instant `k`, if its trajectory
/// reaches that far.
pub(crate) fn neighbour_position<'a>(
    nb: &Neighbour<'a>,
    k: usize,
    dim: usize,
) -> Option<&'a [f64]> {
    nb.positions.get(k * dim..(k + 1) * dim)
}

/// `‖p(x) − q‖²` over the position components of `x`.
pub(crate) fn squared_distance(ocp: &Dfhocp, x: &[f64], q: &[f64]) -> f64 {
    ocp.data
        .position
        .iter()
        .zip(q)
        .map(|(&i, &qi)| (x[i] - qi).powi(2))
        .sum()
}

/// `(x − x_d)ᵀ W (x − x_d)`.
pub(crate) fn weighted_deviation(w: &nalgebra::DMatrix<f64>, x: &[f64], reference: &[f64]) -> f64 {
    let n = x.len();
    let mut total = 0.0;
    for i in 0..n {
        let di = x[i] - reference[i];
        for j in 0..n {
            total += di * w[(i, j)] * (x[j] - reference[j]);
        }
    }
    total
}

/// Calls `visit(slot, id, g, gradient)` for every smooth constraint active at
/// instant `k ≥ 1` with state `x`, in slot order.
pub(crate) fn for_each<'a>(
    ocp: &Dfhocp,
    neighbours: &[Neighbour<'a>],
    capacity: usize,
    form: DistanceForm,
    k: usize,
    x: &[f64],
    mut visit: impl FnMut(usize, ConstraintId, f64, Gradient<'a>),
) {
    let n = ocp.n;
    if let Some(b) = &ocp.data.state_bounds {
        for j in 0..n {
            if b.lower[j].is_finite() {
                let id = ConstraintId::StateLower {
                    stage: k,
                    component: j,
                };
                visit(
                    2 * j,
                    id,
                    b.lower[j] - x[j],
                    Gradient::Coordinate {
                        index: j,
                        sign: -1.0,
                    },
                );
            }
            if b.upper[j].is_finite() {
                let id = ConstraintId::StateUpper {
                    stage: k,
                    component: j,
                };
                visit(
                    2 * j + 1,
                    id,
                    x[j] - b.upper[j],
                    Gradient::Coordinate {
                        index: j,
                        sign: 1.0,
                    },
                );
            }
        }
    }
    let dim = ocp.data.position.len();
    for (i, nb) in neighbours.iter().enumerate() {
        let Some(q) = neighbour_position(nb, k, dim) else {
            continue;
        };
        let d2 = squared_distance(ocp, x, q);
        let r = d2.sqrt();
        let slot = 2 * n + 2 * i;
        // `g` of the distance `r` to the bound `bound`, with `sign` +1 for
        // an upper bound (connectivity), −1 for a lower one (collision).
        let distance = |bound: f64, sign: f64| match form {
            DistanceForm::Length => (sign * (r - bound), Gradient::Distance { q, r, sign }),
            DistanceForm::Squared => (
                sign * (d2 - bound * bound),
                Gradient::SquaredDistance { q, sign },
            ),
        };
        if let Some(dmin) = nb.min_distance {
            let id = ConstraintId::Collision {
                stage: k,
                neighbour: i,
            };
            let (g, gradient) = distance(dmin, -1.0);
            visit(slot, id, g, gradient);
        }
        if let Some(dmax) = nb.max_distance {
            let id = ConstraintId::Connectivity {
                stage: k,
                neighbour: i,
            };
            let (g, gradient) = distance(dmax, 1.0);
            visit(slot + 1, id, g, gradient);
        }
    }
    if k == ocp.data.horizon.steps {
        if let Some(level) = ocp.data.terminal_level {
            let v = weighted_deviation(&ocp.data.p, x, &ocp.data.target);
            visit(
                slots_per_stage(n, capacity) - 1,
                ConstraintId::Terminal,
                v - level,
                Gradient::Terminal,
            );
        }
    }
}

/// Adds `weight · ∇g(x)` to `out`.
pub(crate) fn add_gradient(
    ocp: &Dfhocp,
    gradient: Gradient<'_>,
    weight: f64,
    x: &[f64],
    out: &mut [f64],
) {
    match gradient {
        Gradient::Coordinate { index, sign } => out[index] += weight * sign,
        Gradient::Distance { q, r, sign } => {
            let position = &ocp.data.position;
            if r > 0.0 {
                for (&i, &qi) in position.iter().zip(q) {
                    out[i] += weight * sign * (x[i] - qi) / r;
                }
            } else if let Some(&i) = position.first() {
                out[i] += weight * sign;
            }
        }
        Gradient::SquaredDistance { q, sign } => {
            for (&i, &qi) in ocp.data.position.iter().zip(q) {
                out[i] += weight * sign * 2.0 * (x[i] - qi);
            }
        }
        Gradient::Terminal => add_weighted_gradient(&ocp.data.p, weight, x, &ocp.data.target, out),
    }
}

/// Adds `weight · 2 W (x − reference)` to `out` (the gradient of the weighted deviation, `W` symmetric).
pub(crate) fn add_weighted_gradient(
    w: &nalgebra::DMatrix<f64>,
    weight: f64,
    x: &[f64],
    reference: &[f64],
    out: &mut [f64],
) {
    let n = x.len();
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..n {
            s += w[(i, j)] * (x[j] - reference[j]);
        }
        out[i] += 2.0 * weight * s;
    }
}

/// Adds the positive semidefinite part of `weight · ∇²g` at `x` to the
/// row-major `n × n` matrix `out` (connectivity: `weight (I − e eᵀ)/r` on
/// the position block, `e = (p − q)/r`, or `2 weight I` in the squared
/// form; terminal: `2 weight P`; boxes and collisions contribute nothing
/// PSD), for the generalised Gauss–Newton Hessian.
pub(crate) fn add_convex_curvature(
    ocp: &Dfhocp,
    gradient: Gradient<'_>,
    weight: f64,
    x: &[f64],
    out: &mut [f64],
) {
    let n = ocp.n;
    match gradient {
        Gradient::Coordinate { .. } => {}
        Gradient::Distance { q, r, sign } => {
            if sign > 0.0 && r > 0.0 {
                let position = &ocp.data.position;
                for (a, (&i, &qi)) in position.iter().zip(q).enumerate() {
                    for (&j, &qj) in position.iter().zip(q).skip(a) {
                        let identity = if i == j { 1.0 } else { 0.0 };
                        let v = weight * (identity - (x[i] - qi) * (x[j] - qj) / (r * r)) / r;
                        out[i * n + j] += v;
                        if i != j {
                            out[j * n + i] += v;
                        }
                    }
                }
            }
        }
        Gradient::SquaredDistance { sign, .. } => {
            if sign > 0.0 {
                for &i in &ocp.data.position {
                    out[i * n + i] += 2.0 * weight;
                }
            }
        }
        Gradient::Terminal => {
            for i in 0..n {
                for j in 0..n {
                    out[i * n + j] += 2.0 * weight * ocp.data.p[(i, j)];
                }
            }
        }
    }
}

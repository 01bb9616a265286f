//! Projected Gauss–Newton over the input box (Bertsekas' projected Newton
//! method, 1982) — the alternative inner solver to [`super::panoc`].
//!
//! At `u` with gradient `g`: the ε-active set `A` holds the components at a
//! bound (within `ε = min(ε₀, ‖r‖_∞)`) whose gradient pushes outward; they
//! take the scaled projected gradient step `d_i = Π(u_i − g_i/(2R)_ii) − u_i`,
//! and the free components the Gauss–Newton step of the model with the
//! active ones at those values (by the Riccati recursion of
//! [`super::riccati`], with passes on the penalty terms' active set); the
//! step is `u(α) = Π(u + α d)` with Armijo backtracking on
//! `f(u) − f(u(α)) ≥ σ (α Σ_F −g_i d_i + Σ_A g_i (u_i − u_i(α)))`.
//! Stops when the fixed-point residual `‖u − Π(u − ∇f(u))‖_∞ ≤ tolerance`.
//! Near a solution with the active set identified, the iteration is
//! Gauss–Newton on the free inputs: quadratic on zero-residual problems,
//! fast linear otherwise.

use dynamics::Model;

use super::inner::{InnerOutcome, Objective, StageBox};

const ARMIJO: f64 = 1e-4;
const ACTIVE_EPSILON: f64 = 1e-3;

/// Work vectors, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct ProjectedNewton {
    g: Vec<f64>,
    d: Vec<f64>,
    trial: Vec<f64>,
    active: Vec<bool>,
    passes: usize,
    backtracks: usize,
}

impl ProjectedNewton {
    /// Work vectors for `dim` inputs; `passes` active-set passes per
    /// direction, `backtracks` trials per line search.
    pub(crate) fn new(dim: usize, passes: usize, backtracks: usize) -> Self {
        Self {
            g: vec![0.0; dim],
            d: vec![0.0; dim],
            trial: vec![0.0; dim],
            active: vec![false; dim],
            passes,
            backtracks,
        }
    }

    /// Minimises the objective over the box from `u` (overwritten).
    pub(crate) fn solve<M: Model>(
        &mut self,
        bounds: StageBox<'_>,
        u: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
        objective: &mut Objective<'_, '_, '_, M>,
    ) -> InnerOutcome {
        let dim = u.len();
        bounds.project(u);
        let mut f = objective.value_and_gradient(u, &mut self.g);
        if !f.is_finite() {
            return InnerOutcome {
                iterations: 0,
                residual: f64::INFINITY,
                converged: false,
                finite: false,
            };
        }
        for iteration in 0..max_iterations {
            let residual = self.residual(bounds, u);
            if residual <= tolerance {
                return InnerOutcome {
                    iterations: iteration,
                    residual,
                    converged: true,
                    finite: true,
                };
            }
            self.direction(bounds, u, ACTIVE_EPSILON.min(residual), objective);
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..self.backtracks {
                let mut predicted = 0.0;
                for i in 0..dim {
                    let z = (u[i] + alpha * self.d[i]).clamp(bounds.lower(i), bounds.upper(i));
                    self.trial[i] = z;
                    predicted += if self.active[i] {
                        self.g[i] * (u[i] - z)
                    } else {
                        -alpha * self.g[i] * self.d[i]
                    };
                }
                let ft = objective.value(&self.trial);
                if ft.is_finite() && f - ft >= ARMIJO * predicted {
                    accepted = true;
                    break;
                }
                alpha *= 0.5;
            }
            if !accepted {
                return InnerOutcome {
                    iterations: iteration,
                    residual,
                    converged: false,
                    finite: true,
                };
            }
            u.copy_from_slice(&self.trial);
            f = objective.value_and_gradient(u, &mut self.g);
        }
        let residual = self.residual(bounds, u);
        InnerOutcome {
            iterations: max_iterations,
            residual,
            converged: residual <= tolerance,
            finite: true,
        }
    }

    /// `‖u − Π(u − g)‖_∞`.
    fn residual(&self, bounds: StageBox<'_>, u: &[f64]) -> f64 {
        (0..u.len()).fold(0.0, |m: f64, i| {
            let p = (u[i] - self.g[i]).clamp(bounds.lower(i), bounds.upper(i));
            m.max((u[i] - p).abs())
        })
    }

    /// The projected Newton direction into `self.d`, the active set into
    /// `self.active`. Active inputs take the scaled projected gradient step
    /// `Π(u − g/(2R)) − u` and enter the Gauss–Newton model with it. If the
    /// passes on the penalty terms end in a step that does not descend on
    /// the free inputs (`Σ_F g_i d_i ≥ 0`, possible when the pass budget
    /// runs out before the model's active set settles), the plain
    /// Gauss–Newton step of pass 1 is taken instead: it always descends.
    fn direction<M: Model>(
        &mut self,
        bounds: StageBox<'_>,
        u: &[f64],
        epsilon: f64,
        objective: &mut Objective<'_, '_, '_, M>,
    ) {
        for i in 0..u.len() {
            let at_lower = u[i] <= bounds.lower(i) + epsilon && self.g[i] > 0.0;
            let at_upper = u[i] >= bounds.upper(i) - epsilon && self.g[i] < 0.0;
            self.active[i] = at_lower || at_upper;
            if self.active[i] {
                let scaled = u[i] - self.g[i] / objective.input_curvature(i);
                self.d[i] = scaled.clamp(bounds.lower(i), bounds.upper(i)) - u[i];
            }
        }
        objective.newton_direction(u, &self.active, &mut self.d, self.passes);
        if self.passes > 1 && self.free_slope() >= 0.0 {
            objective.newton_direction(u, &self.active, &mut self.d, 1);
        }
    }

    /// `Σ_F g_i d_i` over the free inputs.
    fn free_slope(&self) -> f64 {
        (0..self.d.len())
            .filter(|&i| !self.active[i])
            .map(|i| self.g[i] * self.d[i])
            .sum()
    }
}

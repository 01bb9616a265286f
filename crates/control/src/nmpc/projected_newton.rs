//! Projected Gauss–Newton over the input box (Bertsekas' projected Newton
//! method, 1982) — the alternative inner solver to [`super::panoc`], with the
//! Hessian of [`super::sensitivity`].
//!
//! At `u` with gradient `g`: the ε-active set `A` holds the components at a
//! bound (within `ε = min(ε₀, ‖r‖_∞)`) whose gradient pushes outward; the
//! free components take the Newton step `d_F = −H_FF⁻¹ g_F` (Cholesky), the
//! active ones the scaled gradient step `d_i = −g_i / H_ii`; the step is
//! `u(α) = Π(u + α d)` with Armijo backtracking on
//! `f(u) − f(u(α)) ≥ σ (α Σ_F −g_i d_i + Σ_A g_i (u_i − u_i(α)))`.
//! Stops when the fixed-point residual `‖u − Π(u − ∇f(u))‖_∞ ≤ tolerance`.
//! Near a solution with the active set identified, the iteration is
//! Gauss–Newton on the free inputs: quadratic on zero-residual problems,
//! fast linear otherwise.

use dynamics::Model;

use super::inner::{InnerOutcome, Objective, StageBox};

const ARMIJO: f64 = 1e-4;
const ACTIVE_EPSILON: f64 = 1e-3;
const MAX_BACKTRACKS: usize = 40;

/// Work vectors, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct ProjectedNewton {
    g: Vec<f64>,
    d: Vec<f64>,
    trial: Vec<f64>,
    h: Vec<f64>,
    factor: Vec<f64>,
    rhs: Vec<f64>,
    free: Vec<usize>,
    active: Vec<bool>,
}

impl ProjectedNewton {
    pub(crate) fn new(dim: usize) -> Self {
        Self {
            g: vec![0.0; dim],
            d: vec![0.0; dim],
            trial: vec![0.0; dim],
            h: vec![0.0; dim * dim],
            factor: vec![0.0; dim * dim],
            rhs: vec![0.0; dim],
            free: Vec::with_capacity(dim),
            active: vec![false; dim],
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
            objective.hessian(u, &mut self.h);
            self.direction(bounds, u, ACTIVE_EPSILON.min(residual));
            let mut alpha = 1.0;
            let mut accepted = false;
            for _ in 0..MAX_BACKTRACKS {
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

    /// The projected Newton direction into `self.d`, the active set into `self.active`.
    fn direction(&mut self, bounds: StageBox<'_>, u: &[f64], epsilon: f64) {
        let dim = u.len();
        self.free.clear();
        for i in 0..dim {
            let at_lower = u[i] <= bounds.lower(i) + epsilon && self.g[i] > 0.0;
            let at_upper = u[i] >= bounds.upper(i) - epsilon && self.g[i] < 0.0;
            self.active[i] = at_lower || at_upper;
            if self.active[i] {
                self.d[i] = -self.g[i] / self.h[i * dim + i].max(1e-12);
            } else {
                self.free.push(i);
            }
        }
        let nf = self.free.len();
        for (a, &i) in self.free.iter().enumerate() {
            for (b, &j) in self.free.iter().enumerate() {
                self.factor[a * nf + b] = self.h[i * dim + j];
            }
            self.rhs[a] = -self.g[i];
        }
        cholesky_solve(&mut self.factor[..nf * nf], nf, &mut self.rhs[..nf]);
        for (a, &i) in self.free.iter().enumerate() {
            self.d[i] = self.rhs[a];
        }
    }
}

/// Solves `A x = b` in place for symmetric positive definite `A` (row-major,
/// overwritten by its Cholesky factor), `b` overwritten by `x`. Pivots below
/// `1e-12` of the diagonal's scale are lifted, which keeps the direction a
/// descent direction if rounding makes `A` semidefinite.
fn cholesky_solve(a: &mut [f64], n: usize, b: &mut [f64]) {
    let scale = (0..n)
        .fold(0.0, |m: f64, i| m.max(a[i * n + i].abs()))
        .max(1e-300);
    for j in 0..n {
        let mut diag = a[j * n + j] - (0..j).map(|k| a[j * n + k] * a[j * n + k]).sum::<f64>();
        if diag <= 1e-12 * scale {
            diag = 1e-12 * scale;
        }
        let l = diag.sqrt();
        a[j * n + j] = l;
        for i in j + 1..n {
            let v = a[i * n + j] - (0..j).map(|k| a[i * n + k] * a[j * n + k]).sum::<f64>();
            a[i * n + j] = v / l;
        }
    }
    for i in 0..n {
        let v = b[i] - (0..i).map(|k| a[i * n + k] * b[k]).sum::<f64>();
        b[i] = v / a[i * n + i];
    }
    for i in (0..n).rev() {
        let v = b[i] - (i + 1..n).map(|k| a[k * n + i] * b[k]).sum::<f64>();
        b[i] = v / a[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::cholesky_solve;

    #[test]
    fn cholesky_solves_a_spd_system() {
        let mut a = [4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0];
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        cholesky_solve(&mut a, 3, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-12);
        }
    }
}

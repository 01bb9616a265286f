//! The generalised Gauss–Newton Hessian of the penalised objective, from
//! the stage sensitivities `S_k = ∂x_k/∂u` of single shooting:
//! `S_{k+1} = A_k S_k + [0 … B_k … 0]`, and
//! `H = 2 blkdiag(R) + Σ_{k=1}^{N} S_kᵀ W_k S_k` with
//! `W_k = 2Q` (`2P` at `k = N`) plus, for every constraint whose shifted
//! value `g + y/ρ` is positive, `ρ ∇g ∇gᵀ` and the positive semidefinite part
//! of `ρ (g + y/ρ) ∇²g`. `H ⪰ 2 blkdiag(R) ≻ 0`, so the Newton system is
//! always solvable. Cost `O(N³ m² n / 3)` per assembly, from the Jacobians
//! the gradient evaluation already computed.

use dynamics::Model;

use super::adjoint::{Evaluator, Penalty};
use super::constraint::{self, add_convex_curvature, add_gradient};
use super::problem::Problem;

/// Buffers of the assembly, sized once.
#[derive(Debug, Clone)]
pub(crate) struct GaussNewtonHessian {
    s: Vec<f64>,
    tmp: Vec<f64>,
    ws: Vec<f64>,
    w: Vec<f64>,
    grad_g: Vec<f64>,
}

impl GaussNewtonHessian {
    pub(crate) fn new(n: usize, m: usize, steps: usize) -> Self {
        let dim = steps * m;
        Self {
            s: vec![0.0; n * dim],
            tmp: vec![0.0; n * dim],
            ws: vec![0.0; n * dim],
            w: vec![0.0; n * n],
            grad_g: vec![0.0; n],
        }
    }

    /// Writes `H` (row-major, `N m × N m`) at the point of the evaluator's
    /// last rollout with Jacobians.
    pub(crate) fn assemble<M: Model>(
        &mut self,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
        h: &mut [f64],
    ) {
        let ocp = problem.ocp;
        let d = &ocp.data;
        let (n, m, steps) = (ocp.n, ocp.m, d.horizon.steps);
        let dim = steps * m;
        debug_assert_eq!(u.len(), dim);
        h.fill(0.0);
        for k in 0..steps {
            for i in 0..m {
                for j in 0..m {
                    h[(k * m + i) * dim + k * m + j] += 2.0 * d.r[(i, j)];
                }
            }
        }
        self.s.fill(0.0);
        for k in 0..steps {
            let cols = k * m;
            let a = &ev.a[k * n * n..(k + 1) * n * n];
            for i in 0..n {
                for c in 0..cols {
                    self.tmp[i * dim + c] =
                        (0..n).map(|l| a[i * n + l] * self.s[l * dim + c]).sum();
                }
            }
            let b = &ev.b[k * n * m..(k + 1) * n * m];
            for i in 0..n {
                self.s[i * dim..i * dim + cols].copy_from_slice(&self.tmp[i * dim..i * dim + cols]);
                self.s[i * dim + cols..i * dim + cols + m].copy_from_slice(&b[i * m..(i + 1) * m]);
            }
            self.stage_weight(ev, problem, k + 1, penalty);
            let active = cols + m;
            for i in 0..n {
                for c in 0..active {
                    self.ws[i * dim + c] = (0..n)
                        .map(|l| self.w[i * n + l] * self.s[l * dim + c])
                        .sum();
                }
            }
            for r in 0..active {
                for c in r..active {
                    let v: f64 = (0..n)
                        .map(|i| self.s[i * dim + r] * self.ws[i * dim + c])
                        .sum();
                    h[r * dim + c] += v;
                }
            }
        }
        for r in 0..dim {
            for c in 0..r {
                h[r * dim + c] = h[c * dim + r];
            }
        }
    }

    /// `W_k` of the module docs into `self.w`.
    fn stage_weight<M: Model>(
        &mut self,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        k: usize,
        penalty: Penalty<'_>,
    ) {
        let ocp = problem.ocp;
        let d = &ocp.data;
        let n = ocp.n;
        let weight = if k == d.horizon.steps { &d.p } else { &d.q };
        for i in 0..n {
            for j in 0..n {
                self.w[i * n + j] = 2.0 * weight[(i, j)];
            }
        }
        if penalty.rho <= 0.0 {
            return;
        }
        let per_stage = constraint::slots_per_stage(n, ev.capacity);
        let y = penalty.y.map(|y| &y[(k - 1) * per_stage..k * per_stage]);
        let x = &ev.x[k * n..(k + 1) * n];
        let (w, grad_g) = (&mut self.w, &mut self.grad_g);
        constraint::for_each(
            ocp,
            problem.neighbours,
            ev.capacity,
            k,
            x,
            |slot, _, g, gradient| {
                let shifted = g + y.map_or(0.0, |y| y[slot]) / penalty.rho;
                if shifted > 0.0 {
                    grad_g.fill(0.0);
                    add_gradient(ocp, gradient, 1.0, x, grad_g);
                    for i in 0..n {
                        for j in 0..n {
                            w[i * n + j] += penalty.rho * grad_g[i] * grad_g[j];
                        }
                    }
                    add_convex_curvature(ocp, gradient, penalty.rho * shifted, w);
                }
            },
        );
    }
}

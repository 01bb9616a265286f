//! The Gauss–Newton step of the inner problem by a backward Riccati
//! recursion, in `O(N (n³ + n² m + m³))` instead of a dense `N m × N m`
//! Hessian.
//!
//! The generalised Gauss–Newton model of the penalised objective around
//! the current inputs is the linear-quadratic problem along the trajectory
//!
//! `min Σ_k ½ δx_kᵀ W_k δx_k + q_kᵀ δx_k + ½ δu_kᵀ (2R) δu_k + r_kᵀ δu_k`,
//! `δx_{k+1} = A_k δx_k + B_k δu_k`, `δx_0 = 0`,
//!
//! with `q_k`, `r_k` the stage gradients of [`super::adjoint`]
//! (`r_k = 2R(u_k − u_ref)`), and `W_k = 2Q` (`2P` at `k = N`) plus, for
//! every constraint whose shifted value `g + y/ρ` is positive, `ρ ∇g ∇gᵀ`
//! and the positive semidefinite part of `ρ (g + y/ρ) ∇²g`. Its Hessian in
//! `δu` is `2 blkdiag(R) + Σ S_kᵀ W_k S_k ≻ 0` with `S_k = ∂x_k/∂u`, and its
//! gradient at `δu = 0` is `∇f`; so its minimiser is the Newton step
//! `−H⁻¹∇f`. Inputs in the active set are held (`δu_i = 0`): the recursion
//! then gives Bertsekas' reduced step `−H_FF⁻¹ g_F` on the free ones.
//!
//! Value function `½ δxᵀ P_k δx + p_kᵀ δx`: with
//! `H_uu = 2R_FF + B_Fᵀ P B_F`, `H_ux = B_Fᵀ P A`, `h_u = r_F + B_Fᵀ p`,
//! `K = −H_uu⁻¹ H_ux`, `κ = −H_uu⁻¹ h_u`,
//! `P ← W + AᵀPA + H_uxᵀ K`, `p ← q + Aᵀp + H_uxᵀ κ`.

use dynamics::Model;

use super::adjoint::{Evaluator, Penalty};
use super::constraint::{self, add_convex_curvature, add_gradient};
use super::problem::Problem;

/// Buffers of the recursion, sized once.
#[derive(Debug, Clone)]
pub(crate) struct RiccatiStep {
    gain: Vec<f64>,
    feedforward: Vec<f64>,
    free: Vec<usize>,
    free_count: Vec<usize>,
    p: Vec<f64>,
    p_vec: Vec<f64>,
    pa: Vec<f64>,
    pb: Vec<f64>,
    huu: Vec<f64>,
    hux: Vec<f64>,
    hu: Vec<f64>,
    w: Vec<f64>,
    grad_g: Vec<f64>,
    next_p: Vec<f64>,
    next_p_vec: Vec<f64>,
    dx: Vec<f64>,
    dx_next: Vec<f64>,
}

impl RiccatiStep {
    pub(crate) fn new(n: usize, m: usize, steps: usize) -> Self {
        Self {
            gain: vec![0.0; steps * m * n],
            feedforward: vec![0.0; steps * m],
            free: vec![0; steps * m],
            free_count: vec![0; steps],
            p: vec![0.0; n * n],
            p_vec: vec![0.0; n],
            pa: vec![0.0; n * n],
            pb: vec![0.0; n * m],
            huu: vec![0.0; m * m],
            hux: vec![0.0; m * n],
            hu: vec![0.0; m],
            w: vec![0.0; n * n],
            grad_g: vec![0.0; n],
            next_p: vec![0.0; n * n],
            next_p_vec: vec![0.0; n],
            dx: vec![0.0; n],
            dx_next: vec![0.0; n],
        }
    }

    /// Writes the Gauss–Newton step of the free inputs (`active[i] == false`)
    /// into `d`, at the point of the evaluator's last gradient evaluation;
    /// active components of `d` are left untouched.
    pub(crate) fn direction<M: Model>(
        &mut self,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
        active: &[bool],
        d: &mut [f64],
    ) {
        let ocp = problem.ocp;
        let data = &ocp.data;
        let (n, m, steps) = (ocp.n, ocp.m, data.horizon.steps);
        self.stage_weight(ev, problem, steps, penalty);
        self.p.copy_from_slice(&self.w);
        self.p_vec.copy_from_slice(&ev.stage_gradient[steps * n..]);
        for k in (0..steps).rev() {
            if k > 0 {
                // W_k for the update of P below (P_{k+1} is already in `self.p`).
                self.stage_weight(ev, problem, k, penalty);
            }
            let a = &ev.a[k * n * n..(k + 1) * n * n];
            let b = &ev.b[k * n * m..(k + 1) * n * m];
            let free = &mut self.free[k * m..(k + 1) * m];
            let mut mf = 0;
            for j in 0..m {
                if !active[k * m + j] {
                    free[mf] = j;
                    mf += 1;
                }
            }
            self.free_count[k] = mf;
            // PA = P A, PB = P B_F.
            for i in 0..n {
                for j in 0..n {
                    self.pa[i * n + j] = (0..n).map(|l| self.p[i * n + l] * a[l * n + j]).sum();
                }
                for (c, &j) in free[..mf].iter().enumerate() {
                    self.pb[i * m + c] = (0..n).map(|l| self.p[i * n + l] * b[l * m + j]).sum();
                }
            }
            for (r, &jr) in free[..mf].iter().enumerate() {
                for (c, &jc) in free[..mf].iter().enumerate() {
                    self.huu[r * m + c] = 2.0 * data.r[(jr, jc)]
                        + (0..n)
                            .map(|l| b[l * m + jr] * self.pb[l * m + c])
                            .sum::<f64>();
                }
                for j in 0..n {
                    self.hux[r * n + j] = (0..n).map(|l| b[l * m + jr] * self.pa[l * n + j]).sum();
                }
                let rk: f64 = (0..m)
                    .map(|c| 2.0 * data.r[(jr, c)] * (u[k * m + c] - data.input_reference[c]))
                    .sum();
                self.hu[r] = rk + (0..n).map(|l| b[l * m + jr] * self.p_vec[l]).sum::<f64>();
            }
            // K = −H_uu⁻¹ H_ux, κ = −H_uu⁻¹ h_u (H_uu ≻ 0: 2R ≻ 0, P ⪰ 0).
            cholesky_in_place(&mut self.huu, mf, m);
            let gain = &mut self.gain[k * m * n..(k + 1) * m * n];
            for r in 0..mf {
                for j in 0..n {
                    gain[r * n + j] = -self.hux[r * n + j];
                }
            }
            for j in 0..n {
                solve_column(&self.huu, mf, m, gain, j, n);
            }
            let ff = &mut self.feedforward[k * m..(k + 1) * m];
            ff[..mf].iter_mut().zip(&self.hu).for_each(|(f, h)| *f = -h);
            solve_vector(&self.huu, mf, m, &mut ff[..mf]);
            if k == 0 {
                break;
            }
            // P ← W + AᵀPA + H_uxᵀ K, p ← q + Aᵀp + H_uxᵀ κ.
            let q = &ev.stage_gradient[k * n..(k + 1) * n];
            for i in 0..n {
                for j in 0..n {
                    let apa: f64 = (0..n).map(|l| a[l * n + i] * self.pa[l * n + j]).sum();
                    let hk: f64 = (0..mf).map(|r| self.hux[r * n + i] * gain[r * n + j]).sum();
                    self.next_p[i * n + j] = self.w[i * n + j] + apa + hk;
                }
                let ap: f64 = (0..n).map(|l| a[l * n + i] * self.p_vec[l]).sum();
                let hf: f64 = (0..mf).map(|r| self.hux[r * n + i] * ff[r]).sum();
                self.next_p_vec[i] = q[i] + ap + hf;
            }
            for i in 0..n {
                for j in 0..n {
                    self.p[i * n + j] = 0.5 * (self.next_p[i * n + j] + self.next_p[j * n + i]);
                }
            }
            self.p_vec.copy_from_slice(&self.next_p_vec);
        }
        self.dx.fill(0.0);
        for k in 0..steps {
            let a = &ev.a[k * n * n..(k + 1) * n * n];
            let b = &ev.b[k * n * m..(k + 1) * n * m];
            let mf = self.free_count[k];
            let gain = &self.gain[k * m * n..(k + 1) * m * n];
            for r in 0..mf {
                let j = self.free[k * m + r];
                d[k * m + j] = self.feedforward[k * m + r]
                    + (0..n).map(|l| gain[r * n + l] * self.dx[l]).sum::<f64>();
            }
            for i in 0..n {
                let mut v: f64 = (0..n).map(|l| a[i * n + l] * self.dx[l]).sum();
                for r in 0..mf {
                    let j = self.free[k * m + r];
                    v += b[i * m + j] * d[k * m + j];
                }
                self.dx_next[i] = v;
            }
            std::mem::swap(&mut self.dx, &mut self.dx_next);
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

/// In-place Cholesky `A = L Lᵀ` of the leading `size × size` block of a
/// row-major matrix with row stride `stride`; pivots are floored at `1e-12`
/// of the diagonal's scale (rounding only: the matrices here are `⪰ 2R`).
fn cholesky_in_place(a: &mut [f64], size: usize, stride: usize) {
    let scale = (0..size)
        .fold(0.0, |s: f64, i| s.max(a[i * stride + i].abs()))
        .max(1e-300);
    for j in 0..size {
        let diag = a[j * stride + j] - (0..j).map(|k| a[j * stride + k].powi(2)).sum::<f64>();
        let l = diag.max(1e-12 * scale).sqrt();
        a[j * stride + j] = l;
        for i in j + 1..size {
            let v = a[i * stride + j]
                - (0..j)
                    .map(|k| a[i * stride + k] * a[j * stride + k])
                    .sum::<f64>();
            a[i * stride + j] = v / l;
        }
    }
}

/// Solves `L Lᵀ x = b` for `b` given in place.
fn solve_vector(l: &[f64], size: usize, stride: usize, b: &mut [f64]) {
    for i in 0..size {
        b[i] = (b[i] - (0..i).map(|k| l[i * stride + k] * b[k]).sum::<f64>()) / l[i * stride + i];
    }
    for i in (0..size).rev() {
        b[i] = (b[i] - (i + 1..size).map(|k| l[k * stride + i] * b[k]).sum::<f64>())
            / l[i * stride + i];
    }
}

/// Solves `L Lᵀ x = b` for column `j` of the row-major `size × n` matrix `x`.
fn solve_column(l: &[f64], size: usize, stride: usize, x: &mut [f64], j: usize, n: usize) {
    for i in 0..size {
        let v = x[i * n + j]
            - (0..i)
                .map(|k| l[i * stride + k] * x[k * n + j])
                .sum::<f64>();
        x[i * n + j] = v / l[i * stride + i];
    }
    for i in (0..size).rev() {
        let v = x[i * n + j]
            - (i + 1..size)
                .map(|k| l[k * stride + i] * x[k * n + j])
                .sum::<f64>();
        x[i * n + j] = v / l[i * stride + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nmpc::problem::{Bounds, Dfhocp, DfhocpData, Horizon};
    use dynamics::Scalar;
    use nalgebra::{DMatrix, DVector};

    /// A nonlinear plant with 2 states and 2 inputs.
    struct Plant;
    impl Model for Plant {
        fn state_dim(&self) -> usize {
            2
        }
        fn input_dim(&self) -> usize {
            2
        }
        fn rhs<S: Scalar>(&self, _t: f64, x: &[S], u: &[S], dx: &mut [S]) {
            dx[0] = x[1] + u[0] * x[1].cos();
            dx[1] = -x[0].sin() + u[1] + u[0] * u[1] * 0.3;
        }
    }

    /// The reduced Newton step `−H_FF⁻¹ g_F` with the dense
    /// `H = 2 blkdiag(R) + Σ S_kᵀ W_k S_k` built from products of the Jacobians.
    #[test]
    fn riccati_step_equals_the_dense_reduced_newton_step() {
        let steps = 6;
        let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 0.5]);
        let r = DMatrix::from_row_slice(2, 2, &[0.3, 0.05, 0.05, 0.2]);
        let p = DMatrix::from_row_slice(2, 2, &[2.0, 0.1, 0.1, 1.0]);
        let ocp = Dfhocp::new(
            2,
            2,
            DfhocpData {
                horizon: Horizon {
                    steps,
                    step: 0.2,
                    substeps: 2,
                },
                target: vec![0.5, -0.3],
                input_reference: vec![0.1, 0.0],
                q: q.clone(),
                r: r.clone(),
                p: p.clone(),
                input_bounds: Bounds::symmetric(2, 5.0),
                state_bounds: None,
                terminal_level: None,
                position: vec![0, 1],
            },
        )
        .expect("valid");
        let problem = Problem {
            model: &Plant,
            ocp: &ocp,
            t0: 0.0,
            x0: &[1.0, 0.4],
            neighbours: &[],
        };
        let u: Vec<f64> = (0..steps * 2)
            .map(|i| 0.4 * (i as f64 * 0.9).sin())
            .collect();
        let mut ev = Evaluator::new(2, 2, steps, 0);
        let penalty = Penalty { y: None, rho: 0.0 };
        let mut g = vec![0.0; u.len()];
        ev.value_and_gradient(&problem, &u, penalty, &mut g);
        let active: Vec<bool> = (0..u.len()).map(|i| i % 5 == 1).collect();
        let mut d = vec![f64::NAN; u.len()];
        RiccatiStep::new(2, 2, steps).direction(&ev, &problem, &u, penalty, &active, &mut d);

        let dim = steps * 2;
        let mut h = DMatrix::<f64>::zeros(dim, dim);
        for k in 0..steps {
            h.view_mut((2 * k, 2 * k), (2, 2)).copy_from(&(&r * 2.0));
        }
        let a = |k: usize| DMatrix::from_row_slice(2, 2, &ev.a[4 * k..4 * k + 4]);
        let b = |k: usize| DMatrix::from_row_slice(2, 2, &ev.b[4 * k..4 * k + 4]);
        for k in 1..=steps {
            let mut s = DMatrix::<f64>::zeros(2, dim);
            for j in 0..k {
                let mut block = b(j);
                for i in j + 1..k {
                    block = a(i) * block;
                }
                s.view_mut((0, 2 * j), (2, 2)).copy_from(&block);
            }
            let w = if k == steps { &p * 2.0 } else { &q * 2.0 };
            h += s.transpose() * w * &s;
        }
        let free: Vec<usize> = (0..dim).filter(|&i| !active[i]).collect();
        let hff = DMatrix::from_fn(free.len(), free.len(), |i, j| h[(free[i], free[j])]);
        let gf = DVector::from_fn(free.len(), |i, _| -g[free[i]]);
        let dense = hff.cholesky().expect("H ≻ 0").solve(&gf);
        for (c, &i) in free.iter().enumerate() {
            assert!(
                (d[i] - dense[c]).abs() < 1e-10 * (1.0 + dense[c].abs()),
                "input {i}: {} vs {}",
                d[i],
                dense[c]
            );
        }
        assert!(
            active.iter().zip(&d).all(|(&act, v)| !act || v.is_nan()),
            "active components must be left untouched"
        );
    }
}

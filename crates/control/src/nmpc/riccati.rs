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
//! `−H⁻¹∇f`. Held inputs (the active set of the box) enter with fixed
//! values `c`: the recursion gives `−H_FF⁻¹ (g_F + H_FC c)` on the free ones,
//! which is Bertsekas' reduced step for `c = 0`.
//!
//! The penalty `(ρ/2) max(0, g + y/ρ)²` has a kink in its curvature: a term
//! inactive at `u` is invisible to the model above, however far the step
//! pushes into it. Further passes ([`RiccatiStep::direction`]) switch the
//! model's terms on and off along the predicted `δx`, a semismooth Newton
//! iteration on the piecewise-quadratic model `Σ (ρ/2) max(0, g + y/ρ + ∇gᵀ δx)²`.
//! A term on the model's quadratic branch but inactive at `u` adds
//! `ρ (g + y/ρ) ∇g` to `q_k`; a term active at `u` but off the branch
//! removes its share of `q_k`.
//!
//! Value function `½ δxᵀ P_k δx + p_kᵀ δx`: with `p̃ = p + P B_C c`,
//! `H_uu = 2R_FF + B_Fᵀ P B_F`, `H_ux = B_Fᵀ P A`,
//! `h_u = r_F + 2R_FC c + B_Fᵀ p̃`, `K = −H_uu⁻¹ H_ux`, `κ = −H_uu⁻¹ h_u`,
//! `P ← W + AᵀPA + H_uxᵀ K`, `p ← q + Aᵀp̃ + H_uxᵀ κ`.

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
    next_p: Vec<f64>,
    next_p_vec: Vec<f64>,
    dx: Vec<f64>,
    dx_next: Vec<f64>,
    q_model: Vec<f64>,
    shifted_p_vec: Vec<f64>,
    held_step: Vec<f64>,
    held_drift: Vec<f64>,
    input_offset: Vec<f64>,
    /// `P_k`, `p_k` of the last pass (`k = 1, …, N`; row 0 unused).
    value_p: Vec<f64>,
    value_p_vec: Vec<f64>,
    /// Per input: held at its value in the step (not solved for).
    held: Vec<bool>,
    /// The predicted state deviations `δx_0, …, δx_N` of the last pass.
    trajectory: Vec<f64>,
    /// The penalty terms at `u` and the model's active set.
    terms: ModelTerms,
    /// Recursions run, for [`super::SolveWork`].
    pub(crate) recursions: usize,
}

/// The penalty terms at `u`, instant after instant (`start[k]..start[k + 1]`):
/// shifted values `g + y/ρ`, gradients `∇g` (`n` each), and whether the
/// model has them on their quadratic branch.
#[derive(Debug, Clone)]
struct ModelTerms {
    start: Vec<usize>,
    shifted: Vec<f64>,
    grad: Vec<f64>,
    on: Vec<bool>,
    /// `W_k` without the `ρ ∇g ∇gᵀ` terms, `k = 1, …, N` (row 0 unused).
    base_w: Vec<f64>,
}

impl RiccatiStep {
    pub(crate) fn new(n: usize, m: usize, steps: usize, capacity: usize) -> Self {
        let terms = steps * constraint::slots_per_stage(n, capacity);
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
            next_p: vec![0.0; n * n],
            next_p_vec: vec![0.0; n],
            dx: vec![0.0; n],
            dx_next: vec![0.0; n],
            q_model: vec![0.0; n],
            shifted_p_vec: vec![0.0; n],
            held_step: vec![0.0; m],
            held_drift: vec![0.0; n],
            input_offset: vec![0.0; m],
            value_p: vec![0.0; (steps + 1) * n * n],
            value_p_vec: vec![0.0; (steps + 1) * n],
            held: vec![false; steps * m],
            trajectory: vec![0.0; (steps + 1) * n],
            terms: ModelTerms {
                start: vec![0; steps + 2],
                shifted: vec![0.0; terms],
                grad: vec![0.0; terms * n],
                on: vec![false; terms],
                base_w: vec![0.0; (steps + 1) * n * n],
            },
            recursions: 0,
        }
    }

    /// The Gauss–Newton step of the free inputs (`held[i] == false`) into
    /// `d`, at the point of the evaluator's last gradient evaluation. Held
    /// inputs enter the model with the values they have in `d`.
    ///
    /// Pass 1 is the plain Gauss–Newton step: the penalty terms active at
    /// `u` (`g + y/ρ > 0`) are in the model. Each further pass, up to
    /// `passes`, is a semismooth Newton step on the piecewise-quadratic
    /// model in which every term keeps its `max(0, ·)²` form,
    /// `(ρ/2) max(0, g + y/ρ + ∇gᵀ δx_k)²`: the terms that the predicted
    /// `δx` of the last pass makes positive join the model, those it makes
    /// negative leave it. The passes stop when the set repeats. The
    /// recursion then restarts at the last instant whose set changed,
    /// because the value functions after it are unchanged.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn direction<M: Model>(
        &mut self,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
        held: &[bool],
        d: &mut [f64],
        passes: usize,
    ) {
        self.held.copy_from_slice(held);
        self.prepare(ev, problem, penalty);
        let (n, m) = (problem.ocp.n, problem.ocp.m);
        let run = Passes {
            ev,
            problem,
            u,
            rho: penalty.rho,
            passes,
        };
        match (n, m) {
            (2, 2) => self.passes(Fixed::<2, 2>, run, d),
            (4, 2) => self.passes(Fixed::<4, 2>, run, d),
            (3, 3) => self.passes(Fixed::<3, 3>, run, d),
            _ => self.passes(Runtime { n, m }, run, d),
        }
    }

    /// The passes of [`Self::direction`] after `prepare`, with the
    /// dimensions `dims`.
    fn passes<D: Dims, M: Model>(&mut self, dims: D, run: Passes<'_, '_, M>, d: &mut [f64]) {
        let steps = run.problem.ocp.data.horizon.steps;
        let mut changed_up_to = steps;
        for pass in 0..run.passes.max(1) {
            self.pass(dims, run.ev, run.problem, run.u, run.rho, d, changed_up_to);
            self.recursions += 1;
            if pass + 1 >= run.passes {
                break;
            }
            match self.terms.switch(dims.n(), steps, &self.trajectory) {
                Some(k) => changed_up_to = k,
                None => break,
            }
        }
    }

    /// Evaluates, once per step, every penalty term at `u`: its shifted
    /// value `g + y/ρ` and `∇g` per instant, the base weights `W_k` (`2Q`,
    /// `2P` at `k = N`, plus the convex curvature of the terms active at `u`),
    /// and the model's first active set (the terms active at `u`).
    fn prepare<M: Model>(
        &mut self,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        penalty: Penalty<'_>,
    ) {
        let ocp = problem.ocp;
        let d = &ocp.data;
        let (n, steps) = (ocp.n, d.horizon.steps);
        let per_stage = constraint::slots_per_stage(n, ev.capacity);
        let mut count = 0;
        for k in 1..=steps {
            self.terms.start[k] = count;
            let weight = if k == steps { &d.p } else { &d.q };
            let w = &mut self.terms.base_w[k * n * n..(k + 1) * n * n];
            for i in 0..n {
                for j in 0..n {
                    w[i * n + j] = 2.0 * weight[(i, j)];
                }
            }
            if penalty.rho <= 0.0 {
                continue;
            }
            let y = penalty.y.map(|y| &y[(k - 1) * per_stage..k * per_stage]);
            let x = &ev.x[k * n..(k + 1) * n];
            let (shifted_values, grads, on) = (
                &mut self.terms.shifted,
                &mut self.terms.grad,
                &mut self.terms.on,
            );
            constraint::for_each(
                ocp,
                problem.neighbours,
                ev.capacity,
                ev.form,
                k,
                x,
                |slot, _, g, gradient| {
                    let shifted = g + y.map_or(0.0, |y| y[slot]) / penalty.rho;
                    shifted_values[count] = shifted;
                    on[count] = shifted > 0.0;
                    let grad = &mut grads[count * n..(count + 1) * n];
                    grad.fill(0.0);
                    add_gradient(ocp, gradient, 1.0, x, grad);
                    if shifted > 0.0 {
                        add_convex_curvature(ocp, gradient, penalty.rho * shifted, x, w);
                    }
                    count += 1;
                },
            );
        }
        self.terms.start[steps + 1] = count;
    }

    /// One backward Riccati recursion and forward pass over the model with
    /// the current sets: held inputs enter with their values in `d`, the
    /// free ones' step is written into `d`, `δx` into `trajectory`, the
    /// value functions `(P_k, p_k)` into `value_p`, `value_p_vec`.
    #[allow(clippy::too_many_arguments)]
    fn pass<D: Dims, M: Model>(
        &mut self,
        dims: D,
        ev: &Evaluator,
        problem: &Problem<'_, M>,
        u: &[f64],
        rho: f64,
        d: &mut [f64],
        changed_up_to: usize,
    ) {
        let ocp = problem.ocp;
        let data = &ocp.data;
        let (n, m, steps) = (dims.n(), dims.m(), data.horizon.steps);
        let (nn, nm) = (n * n, n * m);
        // Local slices of their exact lengths: with `Fixed` dimensions the
        // compiler sees every index in range.
        let Self {
            gain: gains,
            feedforward: feedforwards,
            free: frees,
            free_count,
            p,
            p_vec,
            pa,
            pb,
            huu,
            hux,
            hu,
            w,
            next_p,
            next_p_vec,
            dx,
            dx_next,
            q_model,
            shifted_p_vec,
            held_step,
            held_drift,
            input_offset,
            value_p,
            value_p_vec,
            held,
            trajectory,
            terms,
            recursions: _,
        } = self;
        let (p, pa, w, next_p) = (&mut p[..nn], &mut pa[..nn], &mut w[..nn], &mut next_p[..nn]);
        let (p_vec, next_p_vec) = (&mut p_vec[..n], &mut next_p_vec[..n]);
        let (mut dx, mut dx_next) = (&mut dx[..n], &mut dx_next[..n]);
        let (q_model, shifted_p_vec) = (&mut q_model[..n], &mut shifted_p_vec[..n]);
        let held_drift = &mut held_drift[..n];
        let (pb, hux, huu) = (&mut pb[..nm], &mut hux[..nm], &mut huu[..m * m]);
        let (hu, held_step) = (&mut hu[..m], &mut held_step[..m]);
        let input_offset = &mut input_offset[..m];
        // The value functions after the last changed instant are unchanged:
        // the backward recursion restarts from there.
        let start = if changed_up_to >= steps {
            terms.stage_weight(n, steps, rho, w, q_model);
            p.copy_from_slice(w);
            let q_n = &ev.stage_gradient[steps * n..][..n];
            for i in 0..n {
                p_vec[i] = q_n[i] + q_model[i];
            }
            steps - 1
        } else {
            let k = changed_up_to;
            p.copy_from_slice(&value_p[(k + 1) * nn..][..nn]);
            p_vec.copy_from_slice(&value_p_vec[(k + 1) * n..][..n]);
            k
        };
        for k in (0..=start).rev() {
            value_p[(k + 1) * nn..][..nn].copy_from_slice(p);
            value_p_vec[(k + 1) * n..][..n].copy_from_slice(p_vec);
            if k > 0 {
                // W_k for the update of P below (P_{k+1} is already in `p`).
                terms.stage_weight(n, k, rho, w, q_model);
            }
            let a = &ev.a[k * nn..][..nn];
            let b = &ev.b[k * nm..][..nm];
            let held = &held[k * m..][..m];
            let free = &mut frees[k * m..][..m];
            let mut mf = 0;
            for j in 0..m {
                if !held[j] {
                    free[mf] = j;
                    mf += 1;
                }
            }
            free_count[k] = mf;
            let free = &free[..mf];
            // δu_k with the free inputs at zero, and p̃ = p + P B_C c: the
            // value gradient shifted by the held inputs.
            let d_k = &d[k * m..][..m];
            let u_k = &u[k * m..][..m];
            for j in 0..m {
                let c = if held[j] { d_k[j] } else { 0.0 };
                held_step[j] = c;
                input_offset[j] = u_k[j] + c - data.input_reference[j];
            }
            for (l, b_row) in b.chunks_exact(m).enumerate() {
                held_drift[l] = b_row.iter().zip(held_step.iter()).map(|(b, c)| b * c).sum();
            }
            for i in 0..n {
                let p_row = &p[i * n..][..n];
                shifted_p_vec[i] = p_vec[i]
                    + p_row
                        .iter()
                        .zip(held_drift.iter())
                        .map(|(p, c)| p * c)
                        .sum::<f64>();
            }
            // PA = P A, PB = P B_F.
            for i in 0..n {
                for j in 0..n {
                    pa[i * n + j] = (0..n).map(|l| p[i * n + l] * a[l * n + j]).sum();
                }
                for (c, &j) in free.iter().enumerate() {
                    pb[i * m + c] = (0..n).map(|l| p[i * n + l] * b[l * m + j]).sum();
                }
            }
            for (r, &jr) in free.iter().enumerate() {
                for (c, &jc) in free.iter().enumerate() {
                    huu[r * m + c] = 2.0 * data.r[(jr, jc)]
                        + (0..n).map(|l| b[l * m + jr] * pb[l * m + c]).sum::<f64>();
                }
                for j in 0..n {
                    hux[r * n + j] = (0..n).map(|l| b[l * m + jr] * pa[l * n + j]).sum();
                }
                // r_F + 2 R_FC c: the input gradient, held inputs at their values.
                let rk: f64 = (0..m)
                    .map(|c| 2.0 * data.r[(jr, c)] * input_offset[c])
                    .sum();
                hu[r] = rk
                    + (0..n)
                        .map(|l| b[l * m + jr] * shifted_p_vec[l])
                        .sum::<f64>();
            }
            // K = −H_uu⁻¹ H_ux, κ = −H_uu⁻¹ h_u (H_uu ≻ 0: 2R ≻ 0, P ⪰ 0).
            cholesky_in_place(huu, mf, m);
            let gain = &mut gains[k * nm..][..nm];
            for r in 0..mf {
                for j in 0..n {
                    gain[r * n + j] = -hux[r * n + j];
                }
            }
            solve_rows(huu, mf, m, &mut gain[..mf * n], n);
            let ff = &mut feedforwards[k * m..][..m];
            ff[..mf]
                .iter_mut()
                .zip(hu.iter())
                .for_each(|(f, h)| *f = -h);
            solve_vector(huu, mf, m, &mut ff[..mf]);
            if k == 0 {
                break;
            }
            // P ← W + AᵀPA + H_uxᵀ K, p ← q + Aᵀp̃ + H_uxᵀ κ.
            let q = &ev.stage_gradient[k * n..][..n];
            for i in 0..n {
                for j in 0..n {
                    let apa: f64 = (0..n).map(|l| a[l * n + i] * pa[l * n + j]).sum();
                    let hk: f64 = (0..mf).map(|r| hux[r * n + i] * gain[r * n + j]).sum();
                    next_p[i * n + j] = w[i * n + j] + apa + hk;
                }
                let ap: f64 = (0..n).map(|l| a[l * n + i] * shifted_p_vec[l]).sum();
                let hf: f64 = (0..mf).map(|r| hux[r * n + i] * ff[r]).sum();
                next_p_vec[i] = q[i] + q_model[i] + ap + hf;
            }
            for i in 0..n {
                for j in 0..n {
                    p[i * n + j] = 0.5 * (next_p[i * n + j] + next_p[j * n + i]);
                }
            }
            p_vec.copy_from_slice(next_p_vec);
        }
        dx.fill(0.0);
        trajectory[..n].fill(0.0);
        for k in 0..steps {
            let a = &ev.a[k * nn..][..nn];
            let b = &ev.b[k * nm..][..nm];
            let mf = free_count[k];
            let gain = &gains[k * nm..][..nm];
            let d_k = &mut d[k * m..][..m];
            for r in 0..mf {
                let j = frees[k * m + r];
                d_k[j] =
                    feedforwards[k * m + r] + (0..n).map(|l| gain[r * n + l] * dx[l]).sum::<f64>();
            }
            for i in 0..n {
                let v: f64 = (0..n).map(|l| a[i * n + l] * dx[l]).sum::<f64>()
                    + (0..m).map(|j| b[i * m + j] * d_k[j]).sum::<f64>();
                dx_next[i] = v;
            }
            std::mem::swap(&mut dx, &mut dx_next);
            trajectory[(k + 1) * n..][..n].copy_from_slice(&*dx);
        }
    }
}

impl ModelTerms {
    /// Sets the model's active set from the shifted terms linearised along
    /// the last pass's `δx` (`trajectory`); the last instant where it
    /// changed, if any.
    #[inline(always)]
    fn switch(&mut self, n: usize, steps: usize, trajectory: &[f64]) -> Option<usize> {
        let mut changed = None;
        for k in 1..=steps {
            let dx = &trajectory[k * n..][..n];
            for t in self.start[k]..self.start[k + 1] {
                let grad = &self.grad[t * n..][..n];
                let linear: f64 = grad.iter().zip(dx).map(|(a, b)| a * b).sum();
                let on = self.shifted[t] + linear > 0.0;
                if on != self.on[t] {
                    changed = Some(k);
                }
                self.on[t] = on;
            }
        }
        changed
    }

    /// `W_k` of the module docs into `w`: the base weight plus
    /// `ρ ∇g ∇gᵀ` for the terms on the model's quadratic branch; and into
    /// `q_model` the correction of the linear term `q_k` for the terms
    /// whose branch differs from the one at `u` (`± ρ (g + y/ρ) ∇g`).
    #[inline(always)]
    fn stage_weight(&self, n: usize, k: usize, rho: f64, w: &mut [f64], q_model: &mut [f64]) {
        let w = &mut w[..n * n];
        let q_model = &mut q_model[..n];
        w.copy_from_slice(&self.base_w[k * n * n..][..n * n]);
        q_model.fill(0.0);
        for t in self.start[k]..self.start[k + 1] {
            let grad = &self.grad[t * n..][..n];
            let shifted = self.shifted[t];
            if self.on[t] {
                for i in 0..n {
                    for j in 0..n {
                        w[i * n + j] += rho * grad[i] * grad[j];
                    }
                }
            }
            // The linear term at u holds ρ max(0, shifted) ∇g; the model
            // wants ρ shifted ∇g on the quadratic branch, 0 off it.
            let correction = match (self.on[t], shifted > 0.0) {
                (true, false) => rho * shifted,
                (false, true) => -rho * shifted,
                _ => 0.0,
            };
            if correction != 0.0 {
                for i in 0..n {
                    q_model[i] += correction * grad[i];
                }
            }
        }
    }
}

/// The arguments of [`RiccatiStep::passes`].
#[derive(Clone, Copy)]
struct Passes<'a, 'p, M: Model> {
    ev: &'a Evaluator,
    problem: &'a Problem<'p, M>,
    u: &'a [f64],
    rho: f64,
    passes: usize,
}

/// The state and input dimensions `n`, `m` of a recursion. [`Fixed`] makes
/// them compile-time constants for the common sizes, so that the compiler
/// unrolls the small loops and drops most bounds checks; [`Runtime`] serves
/// every other size. Both run the same code, in the same order of
/// operations, so they give bit-identical results.
trait Dims: Copy {
    fn n(self) -> usize;
    fn m(self) -> usize;
}

/// Dimensions known at compile time.
#[derive(Clone, Copy)]
struct Fixed<const N: usize, const M: usize>;

impl<const N: usize, const M: usize> Dims for Fixed<N, M> {
    fn n(self) -> usize {
        N
    }
    fn m(self) -> usize {
        M
    }
}

/// Dimensions known at run time only.
#[derive(Clone, Copy)]
struct Runtime {
    n: usize,
    m: usize,
}

impl Dims for Runtime {
    fn n(self) -> usize {
        self.n
    }
    fn m(self) -> usize {
        self.m
    }
}

/// In-place Cholesky `A = L Lᵀ` of the leading `size × size` block of a
/// row-major matrix with row stride `stride`; pivots are floored at `1e-12`
/// of the diagonal's scale (rounding only: the matrices here are `⪰ 2R`).
#[inline(always)]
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
#[inline(always)]
fn solve_vector(l: &[f64], size: usize, stride: usize, b: &mut [f64]) {
    for i in 0..size {
        b[i] = (b[i] - (0..i).map(|k| l[i * stride + k] * b[k]).sum::<f64>()) / l[i * stride + i];
    }
    for i in (0..size).rev() {
        b[i] = (b[i] - (i + 1..size).map(|k| l[k * stride + i] * b[k]).sum::<f64>())
            / l[i * stride + i];
    }
}

/// Solves `L Lᵀ X = B` for the row-major `size × n` matrix `X` given as `B`
/// in place, row operations over all `n` columns at once.
#[inline(always)]
fn solve_rows(l: &[f64], size: usize, stride: usize, x: &mut [f64], n: usize) {
    for i in 0..size {
        let (done, rest) = x.split_at_mut(i * n);
        let row = &mut rest[..n];
        for (k, solved) in done.chunks_exact(n).enumerate() {
            let lik = l[i * stride + k];
            row.iter_mut().zip(solved).for_each(|(r, &v)| *r -= lik * v);
        }
        let d = l[i * stride + i];
        row.iter_mut().for_each(|r| *r /= d);
    }
    for i in (0..size).rev() {
        let (head, tail) = x.split_at_mut((i + 1) * n);
        let row = &mut head[i * n..];
        for (k, solved) in tail.chunks_exact(n).take(size - i - 1).enumerate() {
            let lki = l[(i + 1 + k) * stride + i];
            row.iter_mut().zip(solved).for_each(|(r, &v)| *r -= lki * v);
        }
        let d = l[i * stride + i];
        row.iter_mut().for_each(|r| *r /= d);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nmpc::constraint::DistanceForm;
    use crate::nmpc::problem::{Bounds, Dfhocp, DfhocpData, Horizon, Neighbour};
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

    const STEPS: usize = 6;
    const D_MIN: f64 = 0.3;
    const DIM: usize = 2 * STEPS;

    fn plant_ocp() -> Dfhocp {
        Dfhocp::new(
            2,
            2,
            DfhocpData {
                horizon: Horizon {
                    steps: STEPS,
                    step: 0.2,
                    substeps: 2,
                },
                target: vec![0.5, -0.3],
                input_reference: vec![0.1, 0.0],
                q: DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 0.5]),
                r: DMatrix::from_row_slice(2, 2, &[0.3, 0.05, 0.05, 0.2]),
                p: DMatrix::from_row_slice(2, 2, &[2.0, 0.1, 0.1, 1.0]),
                input_bounds: Bounds::symmetric(2, 5.0),
                state_bounds: None,
                terminal_level: None,
                position: vec![0, 1],
            },
        )
        .expect("valid")
    }

    fn inputs() -> Vec<f64> {
        (0..DIM).map(|i| 0.4 * (i as f64 * 0.9).sin()).collect()
    }

    /// `S_k = ∂x_k/∂u` (`2 × N m`) from products of the Jacobians.
    fn sensitivity(ev: &Evaluator, k: usize) -> DMatrix<f64> {
        let a = |k: usize| DMatrix::from_row_slice(2, 2, &ev.a[4 * k..4 * k + 4]);
        let b = |k: usize| DMatrix::from_row_slice(2, 2, &ev.b[4 * k..4 * k + 4]);
        let mut s = DMatrix::<f64>::zeros(2, DIM);
        for j in 0..k {
            let mut block = b(j);
            for i in j + 1..k {
                block = a(i) * block;
            }
            s.view_mut((0, 2 * j), (2, 2)).copy_from(&block);
        }
        s
    }

    /// The dense `H = 2 blkdiag(R) + Σ S_kᵀ W_k S_k` of the cost alone.
    fn dense_cost_hessian(ev: &Evaluator, ocp: &Dfhocp) -> DMatrix<f64> {
        let d = &ocp.data;
        let mut h = DMatrix::<f64>::zeros(DIM, DIM);
        for k in 0..STEPS {
            h.view_mut((2 * k, 2 * k), (2, 2)).copy_from(&(&d.r * 2.0));
        }
        for k in 1..=STEPS {
            let s = sensitivity(ev, k);
            let w = if k == STEPS { &d.p * 2.0 } else { &d.q * 2.0 };
            h += s.transpose() * w * &s;
        }
        h
    }

    /// The reduced Newton step `−H_FF⁻¹ (g_F + H_FC c)` with held inputs at
    /// values `c`, against the dense `H` built from products of the Jacobians.
    #[test]
    fn riccati_step_equals_the_dense_reduced_newton_step() {
        let ocp = plant_ocp();
        let problem = Problem {
            model: &Plant,
            ocp: &ocp,
            t0: 0.0,
            x0: &[1.0, 0.4],
            neighbours: &[],
        };
        let u = inputs();
        let mut ev = Evaluator::new(2, 2, STEPS, 0, DistanceForm::Length);
        let penalty = Penalty { y: None, rho: 0.0 };
        let mut g = vec![0.0; DIM];
        ev.value_and_gradient(&problem, &u, penalty, &mut g);
        let active: Vec<bool> = (0..DIM).map(|i| i % 5 == 1).collect();
        let held_value = |i: usize| 0.1 * (i as f64).cos();
        let mut d: Vec<f64> = (0..DIM)
            .map(|i| if active[i] { held_value(i) } else { f64::NAN })
            .collect();
        RiccatiStep::new(2, 2, STEPS, 0).direction(&ev, &problem, &u, penalty, &active, &mut d, 1);

        let h = dense_cost_hessian(&ev, &ocp);
        let free: Vec<usize> = (0..DIM).filter(|&i| !active[i]).collect();
        let hff = DMatrix::from_fn(free.len(), free.len(), |i, j| h[(free[i], free[j])]);
        let gf = DVector::from_fn(free.len(), |i, _| {
            let coupling: f64 = (0..DIM)
                .filter(|&j| active[j])
                .map(|j| h[(free[i], j)] * held_value(j))
                .sum();
            -g[free[i]] - coupling
        });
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
            (0..DIM).all(|i| !active[i] || d[i] == held_value(i)),
            "held components keep their values"
        );
    }

    /// The compile-time dimensions (`Fixed`, which `direction` picks for
    /// 2 states and 2 inputs) and the run-time ones give bit-identical
    /// steps, trajectories and value functions, plain and with passes.
    #[test]
    fn fixed_and_runtime_dimensions_agree_bit_for_bit() {
        let ocp = plant_ocp();
        let u = inputs();
        let positions: Vec<f64> = (0..2 * (STEPS + 1))
            .map(|i| 1.0 + 0.1 * (i as f64 * 0.7).cos())
            .collect();
        let neighbours = [Neighbour {
            positions: &positions,
            min_distance: Some(0.8),
            max_distance: None,
        }];
        let problem = Problem {
            model: &Plant,
            ocp: &ocp,
            t0: 0.0,
            x0: &[1.0, 0.4],
            neighbours: &neighbours,
        };
        let mut ev = Evaluator::new(2, 2, STEPS, 1, DistanceForm::Length);
        let penalty = Penalty { y: None, rho: 30.0 };
        let mut g = vec![0.0; DIM];
        ev.value_and_gradient(&problem, &u, penalty, &mut g);
        let held: Vec<bool> = (0..DIM).map(|i| i % 5 == 1).collect();
        for passes in [1, 12] {
            let start: Vec<f64> = (0..DIM).map(|i| 0.1 * (i as f64).cos()).collect();
            let mut fixed = RiccatiStep::new(2, 2, STEPS, 1);
            let mut d_fixed = start.clone();
            fixed.direction(&ev, &problem, &u, penalty, &held, &mut d_fixed, passes);
            let mut runtime = RiccatiStep::new(2, 2, STEPS, 1);
            let mut d_runtime = start;
            runtime.held.copy_from_slice(&held);
            runtime.prepare(&ev, &problem, penalty);
            let run = Passes {
                ev: &ev,
                problem: &problem,
                u: &u,
                rho: penalty.rho,
                passes,
            };
            runtime.passes(Runtime { n: 2, m: 2 }, run, &mut d_runtime);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&d_fixed), bits(&d_runtime), "steps, {passes} passes");
            assert_eq!(bits(&fixed.trajectory), bits(&runtime.trajectory));
            assert_eq!(bits(&fixed.value_p), bits(&runtime.value_p));
            assert_eq!(bits(&fixed.value_p_vec), bits(&runtime.value_p_vec));
            assert!(d_fixed.iter().all(|x| x.is_finite()));
        }
    }

    /// With passes on the penalty terms, the step is the minimiser of the
    /// convex piecewise-quadratic model
    /// `∇Jᵀδ + ½ δᵀ H δ + Σ_t (ρ/2) max(0, s_t + c_tᵀ δ)²`
    /// (`s_t = g_t`, `c_t = S_kᵀ ∇g_t`, collisions with a neighbour that
    /// sits on the predicted path). The minimiser is found independently by
    /// trying every active set of the terms and keeping the consistent one.
    #[test]
    fn passes_minimise_the_piecewise_quadratic_model() {
        let ocp = plant_ocp();
        let u = inputs();
        let x0 = [1.0, 0.4];
        // The neighbour sits just off the path that the plain step predicts
        // without it, so that step runs into it.
        let mut ev = Evaluator::new(2, 2, STEPS, 1, DistanceForm::Length);
        let mut riccati = RiccatiStep::new(2, 2, STEPS, 1);
        let alone = Problem {
            model: &Plant,
            ocp: &ocp,
            t0: 0.0,
            x0: &x0,
            neighbours: &[],
        };
        let mut g = vec![0.0; DIM];
        let penalty = Penalty { y: None, rho: 30.0 };
        ev.value_and_gradient(&alone, &u, penalty, &mut g);
        let held = vec![false; DIM];
        let mut unaware = vec![0.0; DIM];
        riccati.direction(&ev, &alone, &u, penalty, &held, &mut unaware, 1);
        let positions: Vec<f64> = (0..ev.x.len())
            .map(|i| ev.x[i] + riccati.trajectory[i] + if i % 2 == 0 { 0.05 } else { -0.03 })
            .collect();
        let neighbours = [Neighbour {
            positions: &positions,
            min_distance: Some(D_MIN),
            max_distance: None,
        }];
        let problem = Problem {
            model: &Plant,
            ocp: &ocp,
            t0: 0.0,
            x0: &x0,
            neighbours: &neighbours,
        };
        let rho = penalty.rho;
        ev.value_and_gradient(&problem, &u, penalty, &mut g);
        let mut plain = vec![0.0; DIM];
        riccati.direction(&ev, &problem, &u, penalty, &held, &mut plain, 1);
        let mut d = vec![0.0; DIM];
        riccati.direction(&ev, &problem, &u, penalty, &held, &mut d, 50);

        // Terms: collision at k = 1..N, `s = d_min − ‖p − q‖`, `∇g = −(p − q)/‖p − q‖`
        // (the default distance form).
        let h = dense_cost_hessian(&ev, &ocp);
        let mut grad_cost = DVector::from_column_slice(&g);
        let mut terms = Vec::new();
        for k in 1..=STEPS {
            let (p, q) = (&ev.x[2 * k..2 * k + 2], &positions[2 * k..2 * k + 2]);
            let r = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
            let s = D_MIN - r;
            let grad_g = DVector::from_vec(vec![-(p[0] - q[0]) / r, -(p[1] - q[1]) / r]);
            let c = sensitivity(&ev, k).transpose() * grad_g;
            grad_cost -= &c * (rho * s.max(0.0));
            terms.push((s, c));
        }
        let model = |delta: &DVector<f64>| {
            grad_cost.dot(delta)
                + 0.5 * delta.dot(&(&h * delta))
                + terms
                    .iter()
                    .map(|(s, c)| 0.5 * rho * (s + c.dot(delta)).max(0.0).powi(2))
                    .sum::<f64>()
        };
        let mut best: Option<DVector<f64>> = None;
        for pattern in 0..1u32 << STEPS {
            let on = |t: usize| pattern >> t & 1 == 1;
            let mut ha = h.clone();
            let mut rhs = -grad_cost.clone();
            for (_, (s, c)) in terms.iter().enumerate().filter(|(t, _)| on(*t)) {
                ha += c * c.transpose() * rho;
                rhs -= c * (rho * s);
            }
            let delta = ha.cholesky().expect("H ≻ 0").solve(&rhs);
            let consistent = terms
                .iter()
                .enumerate()
                .all(|(t, (s, c))| (s + c.dot(&delta) > 0.0) == on(t));
            if consistent && best.as_ref().is_none_or(|b| model(&delta) < model(b)) {
                best = Some(delta);
            }
        }
        let best = best.expect("the convex model has a minimiser");
        let plain = DVector::from_vec(plain);
        assert!(
            model(&best) < model(&plain) - 1e-6,
            "the fixture must make the plain step miss terms"
        );
        for i in 0..DIM {
            assert!(
                (d[i] - best[i]).abs() < 1e-9 * (1.0 + best[i].abs()),
                "input {i}: {} vs {}",
                d[i],
                best[i]
            );
        }
    }
}

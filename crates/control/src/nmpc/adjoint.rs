//! The objective of the inner problem and its gradient by an adjoint
//! (backward) sweep over the horizon.
//!
//! Single shooting: the decision variables are the inputs `u_0, …, u_{N-1}`;
//! the states follow from the period map `x_{k+1} = F_k(x_k, u_k)`. With
//! stage terms `ℓ_k(x, u) = ‖x − x_d‖²_Q + ‖u − u_ref‖²_R + π_k(x)`, where
//! `π_k(x) = (ρ/2) Σ_i max(0, g_i(x) + y_i/ρ)²` is the augmented-Lagrangian
//! penalty of the constraints at instant `k` (none at `k = 0`), and terminal
//! term `‖x_N − x_d‖²_P + π_N(x_N)`, the costates
//! `λ_N = ∇V_N(x_N)`, `λ_k = ∇_x ℓ_k + A_kᵀ λ_{k+1}` give
//! `∂J/∂u_k = ∇_u ℓ_k + B_kᵀ λ_{k+1}`, at the price of one forward
//! simulation with Jacobians and one backward pass — `O(N (n + m) n)`
//! beyond the simulation, never finite differences.

use dynamics::Model;

use super::constraint::{
    self, add_gradient, add_weighted_gradient, weighted_deviation, DistanceForm,
};
use super::discretisation::{PeriodJacobian, Rk4};
use super::problem::Problem;

/// Multipliers `y` (in constraint slots, `None` for zero) and penalty `ρ ≥ 0`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Penalty<'a> {
    pub y: Option<&'a [f64]>,
    pub rho: f64,
}

/// Buffers for rollouts and the adjoint sweep, sized once.
#[derive(Debug, Clone)]
pub(crate) struct Evaluator {
    pub(crate) capacity: usize,
    /// How the distance constraints are written.
    pub(crate) form: DistanceForm,
    rk4: Rk4<f64>,
    jacobian: PeriodJacobian,
    /// Predicted states `x_0, …, x_N`, row after row.
    pub(crate) x: Vec<f64>,
    /// `A_k` of the last rollout with Jacobians, row-major, `k = 0, …, N−1`.
    pub(crate) a: Vec<f64>,
    /// `B_k` of the last rollout with Jacobians, row-major.
    pub(crate) b: Vec<f64>,
    lambda: Vec<f64>,
    next_lambda: Vec<f64>,
    /// `∇_x` of the stage term at `x_k` (`k = 1, …, N`; row 0 unused), as
    /// left by the last gradient evaluation: the linear term of the
    /// Gauss–Newton model in [`super::riccati`].
    pub(crate) stage_gradient: Vec<f64>,
    /// The inputs of the last rollout (of `x`), if still valid for the
    /// current problem, and whether `a`, `b` belong to them.
    rolled: Vec<f64>,
    jacobians_valid: bool,
    /// Simulations run (plain, with Jacobians), for [`super::SolveWork`].
    pub(crate) simulations: [usize; 2],
}

impl Evaluator {
    pub(crate) fn new(
        n: usize,
        m: usize,
        steps: usize,
        capacity: usize,
        form: DistanceForm,
    ) -> Self {
        Self {
            capacity,
            form,
            rk4: Rk4::new(n),
            jacobian: PeriodJacobian::new(n, m),
            x: vec![0.0; (steps + 1) * n],
            a: vec![0.0; steps * n * n],
            b: vec![0.0; steps * n * m],
            lambda: vec![0.0; n],
            next_lambda: vec![0.0; n],
            stage_gradient: vec![0.0; (steps + 1) * n],
            rolled: vec![f64::NAN; steps * m],
            jacobians_valid: false,
            simulations: [0; 2],
        }
    }

    /// Forgets the last rollout: the next one simulates again. Called when
    /// the problem (initial state, time) may have changed.
    pub(crate) fn invalidate(&mut self) {
        self.rolled.fill(f64::NAN);
        self.jacobians_valid = false;
    }

    /// Simulates the inputs `u` from `problem.x0`, with Jacobians if asked.
    /// Skipped when `u` is bit for bit the input of the last rollout of the
    /// same problem (and the Jacobians, if asked, were computed): the outer
    /// loop re-evaluates the point where the inner solve stopped.
    pub(crate) fn rollout<M: Model>(
        &mut self,
        problem: &Problem<'_, M>,
        u: &[f64],
        jacobians: bool,
    ) {
        let same = self
            .rolled
            .iter()
            .zip(u)
            .all(|(a, b)| a.to_bits() == b.to_bits());
        if !(same && (self.jacobians_valid || !jacobians)) {
            self.simulate(problem, u, jacobians);
            self.simulations[usize::from(jacobians)] += 1;
            self.rolled.copy_from_slice(u);
            self.jacobians_valid = jacobians;
        }
    }

    fn simulate<M: Model>(&mut self, problem: &Problem<'_, M>, u: &[f64], jacobians: bool) {
        let ocp = problem.ocp;
        let (n, m) = (ocp.n, ocp.m);
        let hz = ocp.data.horizon;
        self.x[..n].copy_from_slice(problem.x0);
        for k in 0..hz.steps {
            let t = problem.t0 + k as f64 * hz.step;
            let (done, rest) = self.x.split_at_mut((k + 1) * n);
            let (xk, next) = (&done[k * n..], &mut rest[..n]);
            let uk = &u[k * m..(k + 1) * m];
            if jacobians {
                let a = &mut self.a[k * n * n..(k + 1) * n * n];
                let b = &mut self.b[k * n * m..(k + 1) * n * m];
                self.jacobian
                    .eval(problem.model, t, hz.step, hz.substeps, xk, uk, next, a, b);
            } else {
                next.copy_from_slice(xk);
                self.rk4
                    .period(problem.model, t, hz.step, hz.substeps, next, uk);
            }
        }
    }

    /// The penalised objective at `u`; `+∞` if the simulation is not finite.
    pub(crate) fn value<M: Model>(
        &mut self,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
    ) -> f64 {
        self.rollout(problem, u, false);
        self.objective(problem, u, penalty)
    }

    /// The penalised objective at `u` and its gradient into `grad`.
    pub(crate) fn value_and_gradient<M: Model>(
        &mut self,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
        grad: &mut [f64],
    ) -> f64 {
        self.rollout(problem, u, true);
        let value = self.objective(problem, u, penalty);
        if value.is_finite() {
            self.backward(problem, u, penalty, grad);
        }
        value
    }

    fn objective<M: Model>(
        &self,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
    ) -> f64 {
        let ocp = problem.ocp;
        let d = &ocp.data;
        let (n, m, steps) = (ocp.n, ocp.m, d.horizon.steps);
        let mut total = 0.0;
        for k in 0..steps {
            total += weighted_deviation(&d.q, &self.x[k * n..(k + 1) * n], &d.target);
            total += weighted_deviation(&d.r, &u[k * m..(k + 1) * m], &d.input_reference);
        }
        total += weighted_deviation(&d.p, &self.x[steps * n..], &d.target);
        if penalty.rho > 0.0 {
            let per_stage = constraint::slots_per_stage(n, self.capacity);
            for k in 1..=steps {
                let y = penalty.y.map(|y| &y[(k - 1) * per_stage..k * per_stage]);
                constraint::for_each(
                    ocp,
                    problem.neighbours,
                    self.capacity,
                    self.form,
                    k,
                    &self.x[k * n..(k + 1) * n],
                    |slot, _, g, _| {
                        let shifted = (g + y.map_or(0.0, |y| y[slot]) / penalty.rho).max(0.0);
                        total += 0.5 * penalty.rho * shifted * shifted;
                    },
                );
            }
        }
        if total.is_finite() {
            total
        } else {
            f64::INFINITY
        }
    }

    /// Adds `∇_x π_k(x_k)` to `out`.
    fn add_penalty_gradient<M: Model>(
        &self,
        problem: &Problem<'_, M>,
        k: usize,
        penalty: Penalty<'_>,
        out: &mut [f64],
    ) {
        if penalty.rho <= 0.0 {
            return;
        }
        let ocp = problem.ocp;
        let n = ocp.n;
        let per_stage = constraint::slots_per_stage(n, self.capacity);
        let y = penalty.y.map(|y| &y[(k - 1) * per_stage..k * per_stage]);
        let x = &self.x[k * n..(k + 1) * n];
        constraint::for_each(
            ocp,
            problem.neighbours,
            self.capacity,
            self.form,
            k,
            x,
            |slot, _, g, gradient| {
                let weight = penalty.rho * (g + y.map_or(0.0, |y| y[slot]) / penalty.rho).max(0.0);
                if weight > 0.0 {
                    add_gradient(ocp, gradient, weight, x, out);
                }
            },
        );
    }

    fn backward<M: Model>(
        &mut self,
        problem: &Problem<'_, M>,
        u: &[f64],
        penalty: Penalty<'_>,
        grad: &mut [f64],
    ) {
        let ocp = problem.ocp;
        let d = &ocp.data;
        let (n, m, steps) = (ocp.n, ocp.m, d.horizon.steps);
        let mut lambda = std::mem::take(&mut self.lambda);
        let mut next = std::mem::take(&mut self.next_lambda);
        lambda.fill(0.0);
        add_weighted_gradient(&d.p, 1.0, &self.x[steps * n..], &d.target, &mut lambda);
        self.add_penalty_gradient(problem, steps, penalty, &mut lambda);
        self.stage_gradient[steps * n..].copy_from_slice(&lambda);
        for k in (0..steps).rev() {
            let g = &mut grad[k * m..(k + 1) * m];
            g.fill(0.0);
            add_weighted_gradient(&d.r, 1.0, &u[k * m..(k + 1) * m], &d.input_reference, g);
            let b = &self.b[k * n * m..(k + 1) * n * m];
            for (i, li) in lambda.iter().enumerate() {
                for j in 0..m {
                    g[j] += b[i * m + j] * li;
                }
            }
            if k == 0 {
                break;
            }
            next.fill(0.0);
            add_weighted_gradient(&d.q, 1.0, &self.x[k * n..(k + 1) * n], &d.target, &mut next);
            self.add_penalty_gradient(problem, k, penalty, &mut next);
            self.stage_gradient[k * n..(k + 1) * n].copy_from_slice(&next);
            let a = &self.a[k * n * n..(k + 1) * n * n];
            for (i, li) in lambda.iter().enumerate() {
                for j in 0..n {
                    next[j] += a[i * n + j] * li;
                }
            }
            std::mem::swap(&mut lambda, &mut next);
        }
        self.lambda = lambda;
        self.next_lambda = next;
    }
}

//! PANOC (Stella, Themelis, Sopasakis, Patrinos 2017): the inner solver for
//! `min f(u)` over the input box of (4.17c), with `f` smooth (the
//! augmented-Lagrangian objective of [`super::adjoint`]).
//!
//! Each iteration takes the projected-gradient step `ū = Π(u − γ∇f(u))`, the
//! fixed-point residual `r = (u − ū)/γ` (zero exactly at the box-constrained
//! stationary points) and an L-BFGS direction `d = −H r`, and searches along
//! `u⁺ = (1 − τ) ū + τ (u + d)` for a decrease of the forward-backward
//! envelope `φ_γ(u) = f(u) − γ⟨∇f(u), r⟩ + (γ/2)‖r‖²` by `σ‖r‖²`. `τ = 0`
//! is the plain projected-gradient step, which always passes, so the method
//! is globally convergent; `τ = 1` near a solution gives superlinear
//! convergence. The step `γ = 0.95/L` follows a local Lipschitz estimate
//! `L`, doubled whenever the descent lemma fails at `ū`.

use dynamics::Model;

use super::inner::{InnerOutcome, Objective, StageBox};
use super::lbfgs::{dot, Lbfgs};

/// Fraction of `1/L` used as the step.
const STEP_FRACTION: f64 = 0.95;
/// Fraction of the guaranteed envelope decrease that the line search demands.
const DECREASE_FRACTION: f64 = 0.5;
/// Below this `τ` the line search takes the projected-gradient step.
const MIN_TAU: f64 = 1.0 / 1024.0;

/// Work vectors of one PANOC solve, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Panoc {
    lbfgs: Lbfgs,
    grad: Vec<f64>,
    ubar: Vec<f64>,
    r: Vec<f64>,
    u_new: Vec<f64>,
    grad_new: Vec<f64>,
    ubar_new: Vec<f64>,
    r_new: Vec<f64>,
    d: Vec<f64>,
    s: Vec<f64>,
    y: Vec<f64>,
}

impl Panoc {
    pub(crate) fn new(dim: usize, memory: usize) -> Self {
        let v = || vec![0.0; dim];
        Self {
            lbfgs: Lbfgs::new(dim, memory),
            grad: v(),
            ubar: v(),
            r: v(),
            u_new: v(),
            grad_new: v(),
            ubar_new: v(),
            r_new: v(),
            d: v(),
            s: v(),
            y: v(),
        }
    }

    /// Minimises `f` over the box from `u`, which is overwritten with the
    /// last projected point `ū`.
    pub(crate) fn solve<M: Model>(
        &mut self,
        bounds: StageBox<'_>,
        u: &mut [f64],
        tolerance: f64,
        max_iterations: usize,
        f: &mut Objective<'_, '_, '_, M>,
    ) -> InnerOutcome {
        self.lbfgs.reset();
        bounds.project(u);
        let fu = f.value_and_gradient(u, &mut self.grad);
        if !fu.is_finite() {
            return InnerOutcome {
                iterations: 0,
                residual: f64::INFINITY,
                converged: false,
                finite: false,
            };
        }
        let mut lipschitz = self.estimate_lipschitz(u, f);
        let mut gamma = STEP_FRACTION / lipschitz;
        half_step(bounds, u, &self.grad, gamma, &mut self.ubar, &mut self.r);
        let mut fbar = f.value(&self.ubar);
        while !descent_holds(fu, fbar, &self.grad, &self.r, gamma, lipschitz) {
            lipschitz *= 2.0;
            gamma /= 2.0;
            half_step(bounds, u, &self.grad, gamma, &mut self.ubar, &mut self.r);
            fbar = f.value(&self.ubar);
        }
        let mut phi = envelope(fu, &self.grad, &self.r, gamma);
        for iteration in 0..max_iterations {
            let residual = inf_norm(&self.r);
            if residual <= tolerance {
                u.copy_from_slice(&self.ubar);
                return InnerOutcome {
                    iterations: iteration,
                    residual,
                    converged: true,
                    finite: true,
                };
            }
            self.d.copy_from_slice(&self.r);
            if self.lbfgs.is_empty() {
                // H = γ I: the direction is the projected-gradient step
                // `u − ū`, the scale L-BFGS would learn (OpEn's convention).
                self.d.iter_mut().for_each(|v| *v *= gamma);
            } else {
                self.lbfgs.apply(&mut self.d);
            }
            let sigma = DECREASE_FRACTION * gamma * (1.0 - gamma * lipschitz) / 2.0;
            let rr = dot(&self.r, &self.r);
            let mut tau = 1.0;
            let (f_new, phi_new) = loop {
                for i in 0..u.len() {
                    self.u_new[i] = (1.0 - tau) * self.ubar[i] + tau * (u[i] - self.d[i]);
                }
                let f_new = f.value_and_gradient(&self.u_new, &mut self.grad_new);
                if f_new.is_finite() {
                    half_step(
                        bounds,
                        &self.u_new,
                        &self.grad_new,
                        gamma,
                        &mut self.ubar_new,
                        &mut self.r_new,
                    );
                    let phi_new = envelope(f_new, &self.grad_new, &self.r_new, gamma);
                    if tau == 0.0 || phi_new <= phi - sigma * rr + 1e-14 * phi.abs() {
                        break (f_new, phi_new);
                    }
                }
                tau = if tau > MIN_TAU { tau / 2.0 } else { 0.0 };
            };
            let mut phi_new = phi_new;
            let mut fbar_new = f.value(&self.ubar_new);
            while !descent_holds(
                f_new,
                fbar_new,
                &self.grad_new,
                &self.r_new,
                gamma,
                lipschitz,
            ) {
                lipschitz *= 2.0;
                gamma /= 2.0;
                self.lbfgs.reset();
                half_step(
                    bounds,
                    &self.u_new,
                    &self.grad_new,
                    gamma,
                    &mut self.ubar_new,
                    &mut self.r_new,
                );
                fbar_new = f.value(&self.ubar_new);
                phi_new = envelope(f_new, &self.grad_new, &self.r_new, gamma);
            }
            for i in 0..u.len() {
                self.s[i] = self.u_new[i] - u[i];
                self.y[i] = self.r_new[i] - self.r[i];
            }
            self.lbfgs.update(&self.s, &self.y);
            u.copy_from_slice(&self.u_new);
            std::mem::swap(&mut self.grad, &mut self.grad_new);
            std::mem::swap(&mut self.ubar, &mut self.ubar_new);
            std::mem::swap(&mut self.r, &mut self.r_new);
            phi = phi_new;
        }
        let residual = inf_norm(&self.r);
        u.copy_from_slice(&self.ubar);
        InnerOutcome {
            iterations: max_iterations,
            residual,
            converged: residual <= tolerance,
            finite: true,
        }
    }

    /// `L ≈ ‖∇f(u + δ) − ∇f(u)‖ / ‖δ‖` with a small componentwise `δ`.
    fn estimate_lipschitz<M: Model>(&mut self, u: &[f64], f: &mut Objective<'_, '_, '_, M>) -> f64 {
        for i in 0..u.len() {
            self.u_new[i] = u[i] + (1e-6 * u[i].abs()).max(1e-6);
        }
        let value = f.value_and_gradient(&self.u_new, &mut self.grad_new);
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..u.len() {
            num += (self.grad_new[i] - self.grad[i]).powi(2);
            den += (self.u_new[i] - u[i]).powi(2);
        }
        let l = (num / den).sqrt();
        if value.is_finite() && l.is_finite() {
            l.max(1e-6)
        } else {
            1.0
        }
    }
}

/// `ū = Π(u − γ g)`, `r = (u − ū)/γ`.
fn half_step(
    bounds: StageBox<'_>,
    u: &[f64],
    g: &[f64],
    gamma: f64,
    ubar: &mut [f64],
    r: &mut [f64],
) {
    for i in 0..u.len() {
        ubar[i] = u[i] - gamma * g[i];
    }
    bounds.project(ubar);
    for i in 0..u.len() {
        r[i] = (u[i] - ubar[i]) / gamma;
    }
}

/// The descent lemma at `ū`: `f(ū) ≤ f(u) − γ⟨∇f, r⟩ + (Lγ²/2)‖r‖²`.
fn descent_holds(fu: f64, fbar: f64, g: &[f64], r: &[f64], gamma: f64, lipschitz: f64) -> bool {
    let bound = fu - gamma * dot(g, r) + 0.5 * lipschitz * gamma * gamma * dot(r, r);
    fbar <= bound + 1e-12 * fu.abs().max(1.0) || lipschitz > 1e15
}

/// `φ_γ(u) = f(u) − γ⟨∇f(u), r⟩ + (γ/2)‖r‖²`.
fn envelope(fu: f64, g: &[f64], r: &[f64], gamma: f64) -> f64 {
    fu - gamma * dot(g, r) + 0.5 * gamma * dot(r, r)
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

//! The interface between the augmented-Lagrangian loop and its inner
//! solvers ([`super::panoc`], [`super::projected_newton`]): the penalised
//! objective at fixed multipliers and penalty, minimised over the input box.

use dynamics::Model;

use super::adjoint::{Evaluator, Penalty};
use super::problem::{Bounds, Problem};
use super::riccati::RiccatiStep;

/// How an inner solve ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct InnerOutcome {
    pub iterations: usize,
    pub residual: f64,
    pub converged: bool,
    /// `false` when the objective was not finite at the starting point.
    pub finite: bool,
}

/// The input box of one stage, repeated over the horizon.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StageBox<'a>(pub &'a Bounds);

impl StageBox<'_> {
    pub(crate) fn project(&self, z: &mut [f64]) {
        for chunk in z.chunks_mut(self.0.lower.len()) {
            self.0.project(chunk);
        }
    }

    pub(crate) fn lower(&self, i: usize) -> f64 {
        self.0.lower[i % self.0.lower.len()]
    }

    pub(crate) fn upper(&self, i: usize) -> f64 {
        self.0.upper[i % self.0.upper.len()]
    }
}

/// The penalised objective `J + π` of [`super::adjoint`] at fixed `y`, `ρ`.
pub(crate) struct Objective<'e, 'p, 'a, M> {
    pub evaluator: &'e mut Evaluator,
    pub riccati: &'e mut RiccatiStep,
    pub problem: &'p Problem<'a, M>,
    pub penalty: Penalty<'p>,
}

impl<M: Model> Objective<'_, '_, '_, M> {
    /// `f(u)`, `+∞` when not finite.
    pub(crate) fn value(&mut self, u: &[f64]) -> f64 {
        self.evaluator.value(self.problem, u, self.penalty)
    }

    /// `f(u)` and `∇f(u)` into `grad` (adjoint sweep).
    pub(crate) fn value_and_gradient(&mut self, u: &[f64], grad: &mut [f64]) -> f64 {
        self.evaluator
            .value_and_gradient(self.problem, u, self.penalty, grad)
    }

    /// The Gauss–Newton step of the inputs not `held` at the point of the
    /// last [`Self::value_and_gradient`] call (held inputs enter with their
    /// values in `d`), with up to `passes` passes on the penalty terms'
    /// active set ([`RiccatiStep::direction`]).
    pub(crate) fn newton_direction(
        &mut self,
        u: &[f64],
        held: &[bool],
        d: &mut [f64],
        passes: usize,
    ) {
        self.riccati.direction(
            self.evaluator,
            self.problem,
            u,
            self.penalty,
            held,
            d,
            passes,
        );
    }

    /// The diagonal of `2R` for input component `i` of the decision vector
    /// (the scaling of the active components' gradient step).
    pub(crate) fn input_curvature(&self, i: usize) -> f64 {
        let r = &self.problem.ocp.data.r;
        let j = i % r.nrows();
        2.0 * r[(j, j)]
    }
}

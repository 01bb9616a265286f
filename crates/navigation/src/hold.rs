//! The hold of every robot: the positions it predicts with every input
//! zero from its current state (beyond the thesis; `docs/navigation.md`,
//! "Fallback").
//!
//! In the sequential priority procedure (Section 7.3.1) a robot solves
//! against the plans the higher-priority robots published this period and
//! against the lower-priority robots' previous predictions, shifted. A
//! lower-priority robot `j` whose own solve then fails must still have a
//! safe candidate, and Chapter 4's shifted solution is not one when the
//! neighbourhood changed. So every robot `i` also keeps the first instant
//! of its plan, the one it applies before anyone solves again, clear of
//! the hold of each lower-priority neighbour `j` (a second collision
//! constraint per such neighbour, at `k = 1` only, so that `i` may still
//! plan through where `j` stands now once `j` has moved), and the fallback
//! judges its candidates against the constraints that protect the others
//! (the higher-priority plans and the lower-priority holds), not against
//! the lower-priority predictions, which those robots replace when they
//! solve after it.
//!
//! For the velocity-controlled robots of (7.1) (`ẋ = J(x) u`) the hold is
//! standing still, and then it is always safe over the period: the
//! higher-priority robots' first steps kept clear of it, and the
//! lower-priority ones solve against it. By induction over the periods no
//! robot is ever left without a safe candidate (up to `accept_violation`,
//! which the margins include, and the clearance between instants of
//! `sampling.rs`). For other models zero input is a coast, and the
//! constraint is kept on the coasting step, with no such induction.

use control::nmpc::Dfhocp;
use dynamics::Model;

use crate::nominal::predict;

/// Every robot's hold over the next period.
pub(crate) struct Holds {
    /// Per robot: its positions at `t_k` and `t_{k+1}` with zero input, or
    /// `None` when zero is not an admissible input of its DFHOCP.
    steps: Vec<Option<Vec<f64>>>,
    /// Per robot: zero inputs over its horizon.
    zeros: Vec<Vec<f64>>,
}

impl Holds {
    /// Buffers for robots with `(ocp, position dimension)` each.
    pub(crate) fn new<'a>(robots: impl Iterator<Item = (&'a Dfhocp, usize)>) -> Holds {
        let (steps, zeros) = robots
            .map(|(ocp, dim)| {
                let bounds = &ocp.data().input_bounds;
                let admissible = bounds
                    .lower
                    .iter()
                    .zip(&bounds.upper)
                    .all(|(&l, &u)| l <= 0.0 && 0.0 <= u);
                let inputs = ocp.data().horizon.steps * ocp.input_dim();
                (admissible.then(|| vec![0.0; 2 * dim]), vec![0.0; inputs])
            })
            .unzip();
        Holds { steps, zeros }
    }

    /// Robot `j`'s hold from `x0` at `t0` under its current DFHOCP.
    pub(crate) fn refresh<M: Model>(
        &mut self,
        j: usize,
        model: &M,
        ocp: &Dfhocp,
        x0: &[f64],
        t0: f64,
    ) {
        if let Some(step) = &mut self.steps[j] {
            predict(model, ocp, x0, &self.zeros[j], t0, step);
        }
    }

    /// Robot `j`'s hold at `t_k` and `t_{k+1}`, if it has one: a
    /// neighbour trajectory that constrains the first instant only.
    pub(crate) fn step(&self, j: usize) -> Option<&[f64]> {
        self.steps[j].as_deref()
    }
}

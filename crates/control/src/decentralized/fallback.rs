//! The fallback of a period without a converged solve, and when it may be
//! applied.
//!
//! The fallback applies the previous plan shifted by one period (its last
//! input repeated) plus `κ`, re-simulated from `x̄_i(t_k)` with the DFHOCP's
//! own discretisation (RK4 substeps) to give the trajectory published.
//!
//! The condition. Lemma 4.1 keeps the real state in the tube `x̄ ⊕ Ω` around
//! the nominal one; the tightened state set `X ⊖ Ω` of (4.17c) is what turns
//! that into `x ∈ X`. A fallback plan was checked against the tightened set
//! only over the horizon of the solve it comes from: after `N` fallbacks in a
//! row (and, with a drift or a neighbour pushing, sooner) its nominal state
//! may leave the set. A fallback is therefore applied only while the nominal
//! state it leads to at `t_{k+1}` stays in the tightened set (within the
//! solver's constraint tolerance); otherwise the run stops with
//! [`super::LoopError::FallbackLeavesTube`] rather than apply an input it
//! knows may break a constraint. A plain count of fallbacks would be no
//! bound: an agent at rest may fall back for ever and stay safe, and one
//! pushed by a drift breaks the set within a few periods.

use dynamics::{rk4_step, Model};

use super::agent::Agent;
use crate::nmpc::ConstraintId;

/// Where the nominal state of a fallback plan leaves the tightened state set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TubeExit {
    /// The bound crossed, at stage 1 (`t_{k+1}`).
    pub constraint: ConstraintId,
    /// By how much, in the state's units (`+∞` for a non-finite state).
    pub amount: f64,
}

/// Simulates `inputs` from `x0` at `t0` with the DFHOCP's discretisation,
/// writing the predicted positions into `out`, and returns the first bound of
/// the tightened state set that the state at stage 1 crosses by more than
/// `tolerance`.
pub(super) fn predict<M: Model>(
    agent: &Agent<M>,
    x0: &[f64],
    inputs: &[f64],
    t0: f64,
    tolerance: f64,
    out: &mut [f64],
) -> Option<TubeExit> {
    let data = agent.ocp.data();
    let (m, position) = (agent.ocp.input_dim(), &data.position);
    let dt = data.horizon.step / data.horizon.substeps as f64;
    let mut x = x0.to_vec();
    let mut exit = None;
    let p = position.len().max(1);
    for (s, row) in out.chunks_mut(p).enumerate() {
        for (o, &c) in row.iter_mut().zip(position) {
            *o = x[c];
        }
        if s == 1 {
            exit = outside(agent, &x, tolerance);
        }
        if s < data.horizon.steps {
            let u = &inputs[s * m..(s + 1) * m];
            for j in 0..data.horizon.substeps {
                let t = t0 + s as f64 * data.horizon.step + j as f64 * dt;
                rk4_step(&agent.model, t, dt, &mut x, u);
            }
        }
    }
    exit
}

/// The first bound of the tightened state set (4.17c) that `x` (the state
/// at stage 1) crosses by more than `tolerance`; a non-finite component is
/// reported as crossing its upper bound by `+∞`.
fn outside<M>(agent: &Agent<M>, x: &[f64], tolerance: f64) -> Option<TubeExit> {
    let bounds = agent.ocp.data().state_bounds.as_ref()?;
    x.iter()
        .zip(bounds.lower.iter().zip(&bounds.upper))
        .enumerate()
        .find_map(|(component, (&v, (&lo, &hi)))| {
            let stage = 1;
            if !v.is_finite() {
                Some(TubeExit {
                    constraint: ConstraintId::StateUpper { stage, component },
                    amount: f64::INFINITY,
                })
            } else if lo - v > tolerance {
                Some(TubeExit {
                    constraint: ConstraintId::StateLower { stage, component },
                    amount: lo - v,
                })
            } else if v - hi > tolerance {
                Some(TubeExit {
                    constraint: ConstraintId::StateUpper { stage, component },
                    amount: v - hi,
                })
            } else {
                None
            }
        })
}

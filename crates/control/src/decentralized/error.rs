//! Errors of the decentralized closed loop.
//!
//! Policy: a team whose parts do not fit together (dimensions, a link to an
//! agent that does not exist, linked agents with different horizons) is
//! reported as [`LoopError::Team`] by [`super::Team::new`]; a DFHOCP that has
//! no solution at `t = 0` (Theorem 4.1 assumes it has) stops the run with
//! [`LoopError::InitialInfeasible`], naming the agent and the constraint;
//! an integration failure stops it with [`LoopError::Integration`].
//! Infeasibility later in the run is not an error: it is handled by the
//! fallback and counted (see [`super::SolveRecord::fallback`]), as long as
//! the fallback keeps the nominal state in the tightened state set; one that
//! does not stops the run with [`LoopError::FallbackLeavesTube`].

use thiserror::Error;

/// Why a closed loop could not be built or run.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum LoopError {
    /// The team's data do not fit together.
    #[error("agent {agent}: {what}")]
    Team {
        /// The agent's label.
        agent: String,
        /// What is wrong.
        what: String,
    },
    /// The DFHOCP of an agent has no (found) solution at `t = 0`.
    #[error(
        "agent {agent}: the DFHOCP (4.17) is infeasible at t = 0 ({status}): {constraint} violated by {violation:.4e}"
    )]
    InitialInfeasible {
        /// The agent's label.
        agent: String,
        /// How the solver ended.
        status: String,
        /// The constraint violated most, with agent labels for neighbours.
        constraint: String,
        /// By how much, in the constraint's units.
        violation: f64,
    },
    /// A fallback would lead the nominal state out of the tightened state
    /// set (4.17c) at the end of the period, where Lemma 4.1 no longer keeps
    /// the real state in the state set.
    #[error(
        "agent {agent}: at period {period}, after {in_a_row} fallback(s) in a row, the shifted plan of its last solution leads the nominal state out of the tightened state set ({constraint} crossed by {amount:.4e}): applying it could break the state constraints"
    )]
    FallbackLeavesTube {
        /// The agent's label.
        agent: String,
        /// The period of the fallback.
        period: usize,
        /// Fallbacks in a row, this one included.
        in_a_row: usize,
        /// The bound crossed, in words.
        constraint: String,
        /// By how much, in the state's units.
        amount: f64,
    },
    /// The real or nominal state could not be integrated over a period.
    #[error("agent {agent}: integration over [{from}, {to}] failed: {message}")]
    Integration {
        /// The agent's label.
        agent: String,
        /// Start of the period.
        from: f64,
        /// End of the period.
        to: f64,
        /// The integrator's message.
        message: String,
    },
}

//! Errors of the NMPC layer: a DFHOCP that cannot be built from its data, or
//! terminal ingredients that do not exist for the given linearisation.
//!
//! Policy: slices of the wrong length handed to a solve (a state of the wrong
//! dimension, a neighbour trajectory of the wrong length, more neighbours than
//! the cache was sized for) are misuse and panic; data a user writes in a
//! scenario (weights, bounds, targets) is validated once by
//! [`super::Dfhocp::new`] and reported here. A solve never errors: its outcome is
//! a [`super::SolveStatus`].

use thiserror::Error;

/// Why a DFHOCP or its terminal ingredients could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NmpcError {
    /// A vector or matrix has the wrong size for the model.
    #[error("{what} has size {found}, expected {expected}")]
    Dimension {
        /// Which datum.
        what: &'static str,
        /// The size that was given.
        found: usize,
        /// The size the model requires.
        expected: usize,
    },
    /// A number that must be finite (and sometimes positive) is not.
    #[error("{what} must be {requirement}, got {value}")]
    BadValue {
        /// Which datum.
        what: &'static str,
        /// What it must satisfy.
        requirement: &'static str,
        /// The value given.
        value: f64,
    },
    /// A box with a lower bound above its upper bound in some component.
    #[error("{what}: component {component} has lower bound {lower} above upper bound {upper}")]
    EmptyBox {
        /// Which box.
        what: &'static str,
        /// The offending component.
        component: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A weight matrix that is not symmetric positive (semi)definite as required.
    #[error("{what} must be symmetric positive {definiteness}")]
    NotDefinite {
        /// Which matrix.
        what: &'static str,
        /// "definite" or "semidefinite".
        definiteness: &'static str,
    },
    /// The target and input handed to the terminal construction are not an
    /// equilibrium of the discretised model.
    #[error(
        "(x_d, u_d) is not an equilibrium of the discrete step: ||F(x_d, u_d) - x_d|| = {residual}"
    )]
    NotAnEquilibrium {
        /// The norm of the step's displacement at the target.
        residual: f64,
    },
    /// The discrete Riccati iteration did not converge: the linearisation is
    /// not stabilisable (Assumption 4.2 fails) or is badly conditioned.
    #[error(
        "the linearisation at the target is not stabilisable (Riccati iteration did not converge)"
    )]
    NotStabilisable,
    /// The model evaluates to NaN or an infinity where the construction
    /// needs it (a division by zero, an overflowing power or exponential):
    /// caught before the number reaches a factorisation.
    #[error("the model is not finite at x = {state:?}, u = {input:?}: component {} of {what} is {value}", component + 1)]
    NonFinite {
        /// What was evaluated: `f(x, u)`, `the Jacobian df/du`, `the period map F` or its Jacobians.
        what: &'static str,
        /// The component (state equation) that is not finite, from 0.
        component: usize,
        /// Its value.
        value: f64,
        /// The state it was evaluated at.
        state: Vec<f64>,
        /// The input it was evaluated at.
        input: Vec<f64>,
    },
    /// No positive terminal-set level passes the checks of the terminal construction.
    #[error("no terminal set: {reason}")]
    NoTerminalSet {
        /// Which condition failed already near the target.
        reason: &'static str,
    },
}

//! [`NavError`]: why a team, a workspace or a request was refused, in the
//! library's terms (the binary adds file locations and CLI advice).

use thiserror::Error;

/// Why the navigation pipeline refused its input or could not proceed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum NavError {
    /// The workspace box is malformed.
    #[error("workspace: {what}")]
    Workspace {
        /// What is wrong.
        what: String,
    },
    /// A RoI is malformed, outside `W`, or overlaps another.
    #[error("RoI {roi}: {what}")]
    Roi {
        /// The RoI's name.
        roi: String,
        /// What is wrong.
        what: String,
    },
    /// A robot class does not make a valid DFHOCP or does not fit `W`.
    #[error("robot class {class}: {what}")]
    Class {
        /// The class's name.
        class: String,
        /// What is wrong.
        what: String,
    },
    /// A robot is malformed, starts outside every RoI, or overlaps another.
    #[error("robot {robot}: {what}")]
    Robot {
        /// The robot's name.
        robot: String,
        /// What is wrong.
        what: String,
    },
    /// A standing assumption of Chapter 7 fails ((7.2), (7.7)).
    #[error("{what}")]
    Assumption {
        /// Which assumption, and by what.
        what: String,
    },
    /// A limit on the work was reached.
    #[error("{what} exceeds its limit of {limit} (setting `{setting}`)")]
    Limit {
        /// What grew too large.
        what: String,
        /// The limit.
        limit: u64,
        /// The library setting that raises it (the binary names its key).
        setting: &'static str,
    },
    /// A robot's task could not be planned (translation refused, a product
    /// beyond its limit, times beyond exact arithmetic). An unsatisfiable
    /// task is not an error: it is a [`crate::synthesis::PlanStatus`].
    #[error("robot {robot}: {what}")]
    Plan {
        /// The robot's name.
        robot: String,
        /// Why.
        what: String,
    },
    /// An execution handed to the checks is malformed (too few samples, a
    /// robot missing).
    #[error("execution: {what}")]
    Execution {
        /// What is wrong.
        what: String,
    },
    /// A result failed its independent re-check: a bug in Marmot, never a
    /// user error.
    #[error("internal error: {what}; please report this")]
    Internal {
        /// What failed.
        what: String,
    },
    /// A robot's first DFHOCP of the execution has no solution: there is
    /// no previous solution to fall back on.
    #[error("robot {robot}: the DFHOCP at period {period} did not converge ({status}) and there is no previous solution to fall back on")]
    Infeasible {
        /// The robot's name.
        robot: String,
        /// The sampling period.
        period: usize,
        /// The solver's status.
        status: String,
    },
}

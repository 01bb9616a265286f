//! The DFHOCP (4.17) of each agent and the solver that runs it online.
//!
//! * [`problem`]: the data — horizon, weights, tightened boxes (4.18), the
//!   terminal set (4.17d), neighbours' predicted trajectories (Remark 4.3).
//! * [`terminal`]: terminal ingredients from the linearisation at the target
//!   (quasi-infinite horizon: LQR gain, Lyapunov terminal weight, set level).
//! * [`solver`]: [`solve`] with a reusable [`Cache`] — an
//!   augmented-Lagrangian loop around a projected Gauss–Newton method over
//!   the input box (Riccati step; PANOC selectable), adjoint gradients, warm
//!   starts from [`Cache::shift`], and the independent [`violation`] check.
//!
//! A per-agent controller builds its [`Dfhocp`] and [`Cache`] once and, every
//! sampling period, builds a [`Problem`] with the measured nominal state and
//! the neighbours' latest trajectories, calls [`solve`], applies
//! `cache.inputs()[..m]`, sends [`Cache::predicted_positions`] to its neighbours and calls
//! [`Cache::shift`] before the next period.
//!
//! ```
//! use control::nmpc::*;
//! use dynamics::{Model, Scalar};
//! use nalgebra::DMatrix;
//!
//! /// `ẋ = u`, one state.
//! struct Integrator;
//! impl Model for Integrator {
//!     fn state_dim(&self) -> usize { 1 }
//!     fn input_dim(&self) -> usize { 1 }
//!     fn rhs<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], dx: &mut [S]) { dx[0] = u[0]; }
//! }
//!
//! let ocp = Dfhocp::new(1, 1, DfhocpData {
//!     horizon: Horizon { steps: 10, step: 0.1, substeps: 1 },
//!     target: vec![1.0],
//!     input_reference: vec![0.0],
//!     q: DMatrix::identity(1, 1),
//!     r: DMatrix::identity(1, 1) * 0.1,
//!     p: DMatrix::identity(1, 1),
//!     input_bounds: Bounds::symmetric(1, 2.0),
//!     state_bounds: None,
//!     terminal_level: None,
//!     position: vec![0],
//! }).expect("valid data");
//! let mut cache = Cache::new(&ocp, 0, SolverSettings::default());
//! let problem = Problem { model: &Integrator, ocp: &ocp, t0: 0.0, x0: &[0.0], neighbours: &[] };
//! let report = solve(&mut cache, &problem, WarmStart::Cold);
//! assert_eq!(report.status, SolveStatus::Converged);
//! assert!(cache.inputs()[0] > 0.0);
//! ```

// Index loops over small dense vectors and matrices read like the formulas.
#![allow(clippy::needless_range_loop)]

mod adjoint;
pub mod constraint;
mod discretisation;
pub mod error;
mod inner;
mod lbfgs;
mod panoc;
pub mod problem;
mod projected_newton;
mod riccati;
pub mod solver;
pub mod terminal;
pub mod violation;

pub use constraint::{ConstraintId, DistanceForm};
pub use error::NmpcError;
pub use problem::{Bounds, Dfhocp, DfhocpData, Horizon, Neighbour, Problem};
pub use solver::{
    solve, Cache, InnerSolver, SolveReport, SolveStatus, SolveWork, SolverSettings, WarmStart,
};
pub use terminal::{
    equilibrium_input, linearise, lqr_gain, lyapunov, terminal_ingredients, terminal_level,
    TerminalDesign, TerminalIngredients,
};
pub use violation::Violation;

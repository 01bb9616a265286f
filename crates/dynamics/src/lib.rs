//! # dynamics
//!
//! Plants and their simulation, independent of any controller:
//!
//! * [`System`]: an ordinary differential equation `ẋ = f(t, x)`;
//! * [`Model`]: a plant `ẋ = f(t, x, u)` generic over `num-dual` scalars,
//!   with [`rk4_step`] for piecewise-constant inputs;
//! * [`Dopri5`]: the adaptive Dormand–Prince 5(4) integrator with error
//!   control, dense output and step statistics;
//! * [`Rosenbrock`]: the linearly implicit Rosenbrock–W method ROS34PW2
//!   for stiff systems that solve their own linear systems ([`Linearised`]);
//! * [`block_tree`]: block matrices coupled along a tree and their LU
//!   factorisation without fill-in;
//! * [`rigid_body`]: the Newton–Euler rigid bodies of thesis (3.1), with the
//!   Euler-angle Jacobian `J_q` of (3.1a) and the disturbances of Section 3.6;
//! * [`random`]: a small seeded generator for drawing plant parameters;
//! * [`jacobian`]: exact Jacobians of a [`Model`] (continuous time and one
//!   RK4 step) by vector dual numbers;
//! * [`expr`]: models and disturbances written as expressions (scenario
//!   files), compiled to a tape evaluated over any [`Scalar`];
//! * [`models`]: the built-in plants of Ch. 4, App. D and App. E, unicycle
//!   and omnidirectional robots.
//!
//! Error policy: misuse at construction (a state of the wrong length) panics;
//! numerical failures (step-size underflow, a singular pitch angle) are
//! returned as [`IntegrationError`] values; bad user input (an expression,
//! a model parameter from a scenario file) is returned as
//! [`expr::ExprError`] or [`models::ModelError`], never a panic.
#![deny(missing_docs)]

pub mod block_tree;
pub mod dopri5;
pub mod expr;
pub mod jacobian;
pub mod model;
pub mod models;
pub mod random;
pub mod rigid_body;
pub mod rosenbrock;
pub mod system;

pub use dopri5::{Dopri5, IntegrationError, Stats, Stepping};
pub use jacobian::{jacobians, Jacobians};
pub use model::{rk4_step, rk4_step_in, Model, Scalar};
pub use random::SplitMix64;
pub use rigid_body::{Disturbance, PitchSingular, RigidBody};
pub use rosenbrock::{Linearised, Rosenbrock};
pub use system::System;

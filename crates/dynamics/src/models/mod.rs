//! Built-in plant models of the tube-based NMPC chapters, each a [`Model`]
//! written once over a generic [`Scalar`](crate::Scalar):
//!
//! * [`Section44Agent`]: the agent of the Chapter 4 simulation (Section 4.4),
//!   with the printed set-up [`Section44Setup::THESIS`];
//! * [`SecondOrder`]: `ẋ = v, v̇ = f(x, v) + G u` of App. D (D.1), with the
//!   drift `f` a [`Field`]: expressions ([`ExprField`](crate::expr::ExprField))
//!   or the built-in [`DampedOscillator`];
//! * [`AuvErrorKinematics`]: the nonholonomic underwater vehicle of App. E in
//!   the error coordinates (E.1)-(E.4), with [`AuvKinematics`] (its
//!   configuration kinematics) and the map [`auv_error`] between them;
//! * [`Unicycle`] and [`Omnidirectional`] robots;
//! * [`ErrorCoordinates`]: any model in the shifted state `e = x - x_d` of
//!   Ch. 4 and (D.4);
//! * [`Plant`]: any of them chosen at run time (an enum, since [`Model`] is
//!   not object-safe).
//!
//! First-order models `ẋ = f(x, u)` from expressions are
//! [`ExprModel`](crate::expr::ExprModel). Equations, thesis references and
//! reconstructed formulas are in `docs/models.md`.
//!
//! [`Model`]: crate::Model

mod error_coordinates;
mod omnidirectional;
mod plant;
pub(crate) mod second_order;
mod section44;
mod unicycle;
mod vehicle;

pub use error_coordinates::ErrorCoordinates;
pub use omnidirectional::Omnidirectional;
pub use plant::Plant;
pub use second_order::{DampedOscillator, Field, SecondOrder};
pub use section44::{Section44Agent, Section44Setup};
pub use unicycle::Unicycle;
pub use vehicle::{auv_error, AuvErrorKinematics, AuvKinematics, HeadingSign};

use thiserror::Error;

/// Why a built-in model's parameters (user input) were refused.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum ModelError {
    /// A parameter is NaN or infinite.
    #[error("{what}: value {value} is not finite")]
    NotFinite {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A vector or matrix of the wrong shape.
    #[error("{what}: expected {expected}, found {found}")]
    Shape {
        /// Which parameter.
        what: &'static str,
        /// The shape required.
        expected: String,
        /// The shape given.
        found: String,
    },
}

/// Checks that every value is finite.
fn finite(what: &'static str, values: &[f64]) -> Result<(), ModelError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(ModelError::NotFinite { what, value }),
        None => Ok(()),
    }
}

//! Offline tube design: the feedback gain, tube radius and tightened sets of
//! Sections 4.2-4.3, App. D and App. E, and the tube feedback `κ` the closed
//! loop adds to the nominal input (Algorithms 1, 4, 5).
//!
//! | file | thesis |
//! |---|---|
//! | [`sets`] | Definition 2.2 (Pontryagin difference with balls), (4.2) |
//! | [`measures`] | spectral norm (4.11) and `λ_min` of the symmetric part (4.5), (D.3) of the `num-dual` Jacobians |
//! | [`sampling`] | the sampled estimate of the constants (a stated method, not a bound) |
//! | [`constants`] | every constant with its source (computed / given) |
//! | [`first_order`] | (4.11), (4.5), (4.13), (4.14), (4.18); App. E (E.8)-(E.13) |
//! | [`second_order`] | App. D: (D.3), (D.9)-(D.11), (D.15) |
//! | [`vehicle`] | App. E: the state set (E.3) and the reconstructed feedback directions |
//! | [`coupling`] | connectivity and collision distances tightened by the tube radii |
//! | [`feedback`] | `κ` of (4.12), (D.8), (E.8); `u = ū + κ` (4.8) |
//! | [`design`] | the result type [`TubeDesign`] |
//! | [`error`] | [`TubeError`], the refusals (Remark 4.8) |
//!
//! # Example
//! ```
//! use control::tube::{BoxSet, Disturbance, FirstOrderProblem, Gain, Region};
//! use dynamics::{Model, Scalar};
//!
//! /// `ẋ = u` in the plane.
//! struct Integrator;
//! impl Model for Integrator {
//!     fn state_dim(&self) -> usize { 2 }
//!     fn input_dim(&self) -> usize { 2 }
//!     fn rhs<S: Scalar>(&self, _t: f64, _x: &[S], u: &[S], dx: &mut [S]) {
//!         dx.copy_from_slice(u);
//!     }
//! }
//!
//! let problem = FirstOrderProblem::new(
//!     &Integrator,
//!     BoxSet::symmetric(2, 5.0),
//!     Region::Box(BoxSet::symmetric(2, 2.0)),
//!     Disturbance::Norm(0.3),
//!     Gain::Given(3.0),
//! );
//! let design = problem.design().unwrap();
//! // L = 0 and J = 1/1.05 (the default safety factor): r = 0.3 · 1.05 / 3.
//! assert!((design.radius - 0.105).abs() < 1e-9);
//! ```

pub mod constants;
pub mod coupling;
pub mod design;
pub mod error;
mod estimate;
pub mod feedback;
pub mod first_order;
pub mod measures;
pub mod sampling;
pub mod second_order;
pub mod sets;
pub mod vehicle;

pub use constants::{Constant, ConstantId, Source};
pub use coupling::{tighten_pair, PairDistances};
pub use design::{DesignKind, TubeDesign};
pub use error::{SetName, TubeError};
pub use feedback::TubeFeedback;
pub use first_order::{FirstOrderProblem, Gain};
pub use sampling::Sampling;
pub use second_order::{SecondOrderGain, SecondOrderProblem};
pub use sets::{BoxSet, Disturbance, Region};

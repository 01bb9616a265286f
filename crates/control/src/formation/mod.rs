//! Prescribed-performance distance- and orientation-based formation control of
//! rigid bodies (thesis Chapter 3).
//!
//! | file | thesis |
//! |---|---|
//! | [`graph`] | Section 2.4 (incidence, orientation, numbering), Section 3.3.1 (edges from sensing radii), Assumption 3.2 |
//! | [`errors`] | (3.4)-(3.5): relative states, distance and orientation errors |
//! | [`performance`] | (3.11)-(3.13): performance functions, `C_col`, `C_con` |
//! | [`transform`] | (3.14)-(3.16), (3.19)-(3.21): normalised and transformed errors |
//! | [`law`] | (3.17) reference velocities, (3.22) the control law, per agent |
//! | [`spec`] | the problem and its validation ((3.3), (3.13), Problem 3.1) |
//! | [`closed_loop`] | sensing, the per-agent laws and the plant (3.1) as one ODE |
//! | `jacobian` | its tree-structured Jacobian (Assumption 3.2) for the implicit integrator |
//! | [`verify`](mod@verify) | Theorem 3.1 checked on a trace, independently of the controller |
//! | [`generate`] | random feasible teams on random trees |

pub mod closed_loop;
pub mod errors;
pub mod generate;
pub mod graph;
mod jacobian;
pub mod law;
mod parallel;
pub mod performance;
pub mod spec;
pub mod transform;
pub mod verify;

pub use closed_loop::{simulate, Integrator, SimulationError, Trace};
pub use graph::{Graph, GraphError};
pub use performance::ExpDecay;
pub use spec::{AgentInit, EdgeSpec, Formation, Problem, Rho0, ValidationError, VelocitySpec};
pub use verify::{verify, Verification};

//! # abstraction
//!
//! Decentralized abstractions of dynamically coupled agents (thesis
//! Chapter 6): each agent's motion, under consensus-type coupling with its
//! neighbours and a bounded free input, becomes a weighted transition system
//! over a well-posed space-time discretization.
//!
//! * [`graph`]: the communication graph, `D(G)`, `L(G)`, `λ2`, `‖D(G)ᵀ‖` (6.1);
//! * [`coupling`]: the general coupled dynamics (6.6) and consensus (6.2);
//! * [`boundedness`]: Theorem 6.1 (`K2`, `R̄`) and the constants of (C1)-(C3);
//! * [`discretization`]: `d_max` and `δt` against (6.8)-(6.9);
//! * [`cuboid`], [`decomposition`], [`cells`]: boxes, the user's labelled
//!   decomposition `S` and the compliant cells `Ŝ` (Section 6.5.2);
//! * [`transition`]: the explicit feedback law of a transition;
//! * [`wts`]: the coupled per-agent WTSs of Def. 6.2, successors on the fly,
//!   conversion to [`mitl::Wts`].
//!
//! The derivation of the feedback law and its input bound is in
//! `docs/abstraction.md`. Errors: see [`error`].
//!
//! # Example: the five agents of Section 6.6
//! ```
//! use abstraction::{Boundedness, Constants, Discretization, Graph, TimeStep};
//!
//! let graph = Graph::path(5).unwrap();
//! let v_max = 10_000.0;
//! let bounds = Boundedness::with_margin(&graph, v_max, 0.01).unwrap();
//! let constants = Constants::consensus(&graph, &bounds);
//! // The thesis's δt = 0.1 violates (6.9) for d_max = 0.25, λ = 0.1:
//! assert!(Discretization::check(constants, 0.1, v_max, 0.25, 0.1).is_err());
//! // ... a δt inside [τ-, τ+] does not.
//! let d = Discretization::choose(constants, 0.1, v_max, 0.25, TimeStep::Largest).unwrap();
//! assert!(d.effort() <= v_max);
//! ```
#![deny(missing_docs)]

pub mod boundedness;
pub mod cells;
pub mod coupling;
pub mod cuboid;
pub mod decomposition;
pub mod discretization;
pub mod error;
pub mod graph;
pub mod synthesis;
pub mod transition;
pub mod wts;

pub use boundedness::{Boundedness, Constants};
pub use cells::{Cell, CellId, Cells, MAX_GRID_CELLS};
pub use coupling::{Consensus, Coupling};
pub use cuboid::Cuboid;
pub use decomposition::{Decomposition, Region};
pub use discretization::{largest_diameter, time_step_interval, Discretization, TimeStep};
pub use error::AbstractionError;
pub use graph::Graph;
pub use transition::{input_bound, reference_endpoint, TransitionLaw};
pub use wts::{Abstraction, AgentWts};

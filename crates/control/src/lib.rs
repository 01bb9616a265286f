//! # control
//!
//! Decentralized controllers for multi-agent teams. [`formation`] is the
//! prescribed-performance formation controller of thesis Chapter 3, with the
//! validation that must pass before it is run, a closed-loop simulator on the
//! rigid bodies of [`dynamics::rigid_body`], and an independent check of the
//! guarantees of Theorem 3.1. [`tube`] and [`nmpc`] are the offline tube
//! design and the DFHOCP solver of Chapter 4, and [`decentralized`] runs
//! them as the team of Algorithm 1 under the sequential priority procedure.
//!
//! Error policy: misuse at construction (a state of the wrong length, an edge
//! list that does not match the graph) panics; a problem that violates the
//! thesis's assumptions is reported as [`formation::ValidationError`]s naming
//! the edge or agent, and a failed simulation as [`formation::SimulationError`].
#![deny(missing_docs)]

pub mod decentralized;
pub mod formation;
pub mod nmpc;
pub mod tube;

//! # abstraction
//!
//! Decentralized abstractions of dynamically coupled agents (thesis
//! Chapter 6): each agent's motion, under consensus-type coupling with its
//! neighbours and a bounded free input, becomes a weighted transition system
//! over a well-posed space-time discretization.
#![deny(missing_docs)]

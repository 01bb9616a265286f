//! Shared fixtures of the integration tests: random formulas (and, beside
//! them, random words), built from the public API only.
#![allow(dead_code)]

pub mod formulas;
pub mod naive;
pub mod words;

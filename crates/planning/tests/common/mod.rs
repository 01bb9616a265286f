//! Shared fixtures of the planner's integration tests: random planning
//! problems ([`problems`]) over mitl's random formulas ([`formulas`], the
//! same file as mitl's tests use). Also included by `tck-zone`'s agreement
//! tests.
#![allow(dead_code)]

#[path = "../../../mitl/tests/common/formulas.rs"]
pub mod formulas;
pub mod problems;

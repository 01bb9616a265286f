//! Timed Büchi automata (thesis Def. 2.15) and the exact translation of MITL
//! into them (for the planning of Chapter 5).
//!
//! * [`automaton`]: the [`Tba`] type, generalized Büchi acceptance;
//! * [`translate()`]: MITL → TBA, exact for the whole language in both semantics;
//! * [`accepts()`]: exact acceptance of lasso words (finite product + SCCs);
//! * [`degeneralize()`]: one acceptance set of locations, by a counter;
//! * [`dot`] and [`tck`]: Graphviz and TChecker printers;
//! * [`ticked`]: an automaton compiled to integer ticks, for explicit-state
//!   exploration (lasso acceptance here, the planning products of the
//!   `planning` crate).
//!
//! `docs/translation.md` states the construction, its proof and its bounds.

pub mod accept;
pub mod automaton;
pub mod degeneralize;
pub mod dot;
pub mod tck;
mod tester;
pub mod ticked;
pub mod translate;

pub use accept::{accepts, accepts_within, AcceptError};
pub use automaton::{
    AcceptanceSet, ClockConstraint, ClockId, Cmp, Edge, LetterConstraint, LocId, Tba,
};
pub use degeneralize::degeneralize;
pub use translate::{translate, translate_within, Limits, TranslateError};

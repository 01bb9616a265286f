//! # planning
//!
//! Cooperative timed planning with individual and team tasks (thesis
//! Chapter 5, Problem 5.1): find one timed run per agent such that each
//! satisfies its agent's MITL formula and the collective run satisfies the
//! team formula, minimising prefix duration plus β times cycle duration, or
//! show that no such runs exist. The logic it plans for (formulas, timed
//! words, the monitor, timed Büchi automata) is the `mitl` crate.
//!
//! The steps of Section 5.3, each exact ([`solve()`]):
//! 1. translate every formula into a TBA ([`mitl::translate()`]);
//! 2. build each agent's local Büchi WTS ([`local`], Def. 5.4) and keep the
//!    states that can still reach an accepting cycle; an agent without one
//!    makes the problem unsatisfiable, decided without the others;
//!    and reduce the live part by bisimulation ([`bisimulation`]);
//! 3. explore the product of the local ones with the team TBA on the fly
//!    ([`global`], Defs. 5.6 and 5.8);
//! 4. search its optimal accepting lasso ([`lasso`]);
//! 5. project it onto the agents' timed runs (Section 5.3.5).
//!
//! Every plan is re-checked before it is returned: each run against its
//! WTS, each agent's word against its formula and the collective word (Defs.
//! 5.2-5.3, composed independently by [`mitl::collective`]) against the
//! team formula, with the monitor. A plan that fails is an internal error,
//! never a result.
//!
//! All durations and clock constants are integers of one tick, `1/scale`
//! with `scale` ([`TickScale`]) the least common multiple of every
//! denominator. Every exploration stays within a [`Budget`] of states and
//! bytes.
//!
//! The local Büchi WTS is built for any [`LabelledSystem`] explored on the
//! fly; [`optimal_run()`] plans one such system against one TBA (steps 2, 4
//! and 5 without a team), for clients whose systems are too large to list.
//!
//! The modules in layers, each using only those below it:
//!
//! | layer | modules |
//! |---|---|
//! | 0 | [`scale`] (ticks), [`budget`] (limits), `state_index` (state tables) |
//! | 1 | [`problem`], [`outcome`], [`system`], [`bisimulation`] |
//! | 2 | [`lasso`] (the optimal lasso search) |
//! | 3 | [`local`] (Def. 5.4) |
//! | 4 | [`global`] (Defs. 5.6, 5.8), [`optimal_run`](mod@optimal_run) |
//! | 5 | `reduction` (the products' quotients), `projection` (Section 5.3.5) |
//! | 6 | [`solve`](mod@solve) |
//! | 7 | [`tck`] (TChecker exports), `file` (feature `serde`: the problem and plan files) |
#![deny(missing_docs)]

pub mod bisimulation;
pub mod budget;
#[cfg(feature = "serde")]
pub mod file;
pub mod global;
pub mod lasso;
pub mod local;
pub mod optimal_run;
pub mod outcome;
pub mod problem;
mod projection;
mod reduction;
pub mod scale;
pub mod solve;
mod state_index;
pub mod system;
pub mod tck;

pub use budget::{Budget, Exceeded};
pub use lasso::{optimal_lasso, Cost, Lasso, Search};
pub use optimal_run::{optimal_run, SystemPlan, SystemRun, SystemRunError};
pub use outcome::{AutomatonStats, Emptiness, Outcome, Plan, ProductStats, Stats, Timings};
pub use problem::{Agent, Options, PlanError, Problem, Progress};
pub use scale::TickScale;
pub use solve::solve;
pub use system::LabelledSystem;
pub use tck::{tck_exports, TckExport};

//! The decentralized tube-based NMPC scheme of Chapter 4 on top of
//! [`crate::nmpc`] and [`crate::tube`]:
//!
//! | file | thesis |
//! |---|---|
//! | [`neighbours`] | the neighbour sets `N_i` from the sensing radii at `t = 0` (Section 4.2.2) |
//! | [`faults`] | injected message loss, delay and reordering ([`Unreliable`], [`FaultPlan`]) |
//! | [`stale`] | the rule for a missing prediction: shifted, distances changed by `2 v̄ Δt` |
//! | [`transport`] | the exchange of predicted trajectories (Section 4.3.2, Remark 4.3) behind the [`Transport`] trait |
//! | [`agent`] | an agent: plant, disturbance, DFHOCP (4.17), feedback `κ`, coupling constraints (4.16) |
//! | [`fallback`] | the fallback's re-simulated plan and the condition under which it is applied |
//! | [`closed_loop`] | Algorithm 1 under the sequential priority procedure, with the fallback policy; one agent alone behind a [`Rendezvous`] |
//! | [`trace`] | what a run records |
//! | [`error`] | [`LoopError`] |
//!
//! The scheme, the protocol and the fallback are described in
//! `docs/tube-nmpc.md`.

pub mod agent;
pub mod closed_loop;
pub mod error;
pub mod fallback;
pub mod faults;
pub mod neighbours;
pub mod stale;
pub mod trace;
pub mod transport;

pub use agent::{Agent, DisturbanceFn, Link, Team};
pub use closed_loop::{
    period_times, run, run_agent, run_agent_from, Arrival, Checkpoint, FeedbackUpdate,
    LoopSettings, Rendezvous,
};
pub use error::LoopError;
pub use faults::{Fate, FaultCounts, FaultPlan, FaultPlanError, Unreliable};
pub use neighbours::{distance, neighbour_sets};
pub use stale::{speed_bound, StaleRead};
pub use trace::{AgentTrace, SolveRecord, Trace};
pub use transport::{shifted_into, InProcess, Message, Transport};

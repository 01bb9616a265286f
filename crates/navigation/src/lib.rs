//! Scalable time-constrained planning of multi-robot teams (thesis
//! Chapter 7): robots in a workspace with regions of interest (RoI), each
//! with its own MITL task, planned one robot at a time on a weighted
//! transition system whose transitions are realised by each robot's
//! decentralized NMPC, executed together with collisions avoided online,
//! and checked against the tasks.
//!
//! | module | thesis |
//! |---|---|
//! | [`workspace`] | `W`, the RoI `B(y_z, p_z)` and the ball predicates (Section 7.2.1) |
//! | [`robot`] | robots (7.1), classes, the team with (7.2), (7.7) checked |
//! | [`table`] | the transition table `t_i(R_s, R_d)` (7.5) |
//! | [`route`] | a planned timed run as the execution follows it |
//! | [`trace`] | what an execution records |
//! | [`sampling`] | the clearances that keep sampled constraints between the instants |
//! | [`duration`] | how long an execution must run to decide the tasks |
//! | [`wts`] | the WTS `T_i` of one robot (Def. 7.3) |
//! | [`synthesis`] | `T_i ⊗ A_i` and its optimal run, per robot (Section 7.3.3) |
//! | [`timed_run`] | the timed run and word of an executed trajectory (Def. 7.1) |
//! | [`relax`] | `relaxBounds` of Algorithm 3 |
//! | [`algorithm3`] | offline collision detection, re-planning, relaxation (Algorithm 3) |
//! | [`verify`] | the independent checks of an execution (Problem 7.1) |
//! | [`pipeline`] | the whole Chapter 7 flow as one call |
//! | [`transition`] | Algorithm 2 for one ordered pair of RoI |
//! | [`tables`] | Algorithm 2 for every pair of every class, in parallel |
//! | [`execution`] | the online execution (7.8) under the sequential procedure (Section 7.3.1) |
//! | [`fallback`] | what a robot applies when its online solve fails (beyond the thesis) |
//! | [`nexus`] | the Section 7.4 set-up |
//! | [`error`] | [`NavError`] |
//!
//! Choices where the thesis is silent are in `docs/navigation.md`.

pub mod algorithm3;
mod avoidance;
pub mod duration;
pub mod error;
pub mod execution;
pub mod fallback;
#[cfg(test)]
mod fixture;
#[cfg(test)]
mod fixtures;
mod hold;
pub mod ids;
pub mod nexus;
mod nominal;
pub mod pipeline;
pub mod relax;
pub mod robot;
pub mod route;
pub mod sampling;
pub mod synthesis;
pub mod table;
pub mod tables;
pub mod timed_run;
pub mod trace;
pub mod transition;
pub mod tube;
pub mod verify;
pub mod workspace;
pub mod wts;

pub use error::NavError;
pub use execution::{execute, BoundedDisturbance, ExecutionSettings};
pub use fallback::Applied;
pub use ids::{ClassId, RobotId, RoiId};
pub use robot::{Robot, RobotClass, Team};
pub use route::Route;
pub use table::{Entry, Failure, TransitionTable};
pub use tables::{transition_table, transition_tables};
pub use trace::{Execution, Leg, RobotTrace, SolveStat};
pub use transition::{
    exact_period, simulate_transition, transition_time, TransitionRun, TransitionSettings,
};
pub use tube::{Feedback, Tube};
pub use workspace::{distance, Roi, Workspace};

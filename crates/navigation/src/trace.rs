//! What an execution of the plans records (Sections 7.3.1 and 7.3.3): the
//! sampled states and inputs of every robot, its solves, and the legs it
//! drove (one DFHOCP-driven transition each). The timed runs of Def. 7.1,
//! the checks and Algorithm 3 read only this.

use std::collections::BTreeSet;
use std::time::Duration;

use control::nmpc::{SolveStatus, SolveWork, Violation};
use mitl::Time;

use crate::fallback::Applied;
use crate::ids::{RobotId, RoiId};

/// One solve of a robot's DFHOCP at a sampling instant.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveStat {
    /// The sampling period `k`.
    pub period: usize,
    /// How the solve ended.
    pub status: SolveStatus,
    /// Inner iterations.
    pub iterations: usize,
    /// Wall-clock time of the solve.
    pub time: Duration,
    /// Neighbours `N_i(t_k)` (7.3) whose trajectories constrained it.
    pub neighbours: usize,
    /// What was applied ([`crate::fallback`]).
    pub applied: Applied,
    /// The solve's independent constraint check (before any fallback).
    pub violation: Violation,
    /// The independent check of what was applied (the solve's when
    /// [`Applied::Solution`]).
    pub applied_violation: f64,
    /// The solve's work (simulations, Riccati recursions).
    pub work: SolveWork,
}

impl SolveStat {
    /// Whether something other than a converged solution was applied.
    pub fn fallback(&self) -> bool {
        self.applied != Applied::Solution
    }
}

/// One transition as driven online: from `from` to `to`, started at
/// period `start` (the arrival period of the previous leg, 0 for the
/// first), ended when the whole ball was inside `to`.
#[derive(Clone, Debug, PartialEq)]
pub struct Leg {
    /// The source RoI `R_{i,s}`.
    pub from: RoiId,
    /// The target RoI `R_{i,d}`.
    pub to: RoiId,
    /// The sampling period the leg started at.
    pub start: usize,
    /// The sampling period at which the whole ball was first inside `to`
    /// (`None`: the execution ended first).
    pub arrival: Option<usize>,
    /// The robots whose collision constraint was active (within its
    /// tolerance) in some solve of the leg: the cluster it manoeuvred
    /// around (Algorithm 3, `collisionClusterMonitoring`).
    pub yielded_to: BTreeSet<RobotId>,
}

/// Everything one robot did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotTrace {
    /// The full state at every output sample ([`Execution::times`]).
    pub states: Vec<Vec<f64>>,
    /// The input applied over each sampling period.
    pub inputs: Vec<Vec<f64>>,
    /// One record per solve.
    pub solves: Vec<SolveStat>,
    /// The legs driven, in order.
    pub legs: Vec<Leg>,
    /// With a tube ([`crate::ExecutionSettings::tubes`]): `‖x − x̄‖`, the
    /// real state's deviation from the nominal one, at every output sample
    /// (as `states`); empty without.
    pub deviation: Vec<f64>,
    /// With a tube: the nominal state `x̄` at every output sample; empty
    /// without.
    pub nominal_states: Vec<Vec<f64>>,
    /// The trajectory the robot published at each sampling instant `t_k`,
    /// after its solve (Sec. 7.3.3): its positions at the `N + 1`
    /// prediction instants of the DFHOCP (7.8), flattened; one per period.
    pub predicted: Vec<Vec<f64>>,
}

/// The execution of all plans together.
#[derive(Clone, Debug, PartialEq)]
pub struct Execution {
    /// The exact sampling period `h`.
    pub h: Time,
    /// Sampling periods executed.
    pub periods: usize,
    /// Output samples per sampling period (sample `k · samples_per_period`
    /// is the sampling instant `t_k = k h`).
    pub samples_per_period: usize,
    /// The output times (seconds), from 0 to `periods · h`.
    pub times: Vec<f64>,
    /// One trace per robot, in priority order.
    pub robots: Vec<RobotTrace>,
}

impl Execution {
    /// The exact time of sampling instant `k`, `k h` (`None` on overflow).
    pub fn instant(&self, k: usize) -> Option<Time> {
        self.h.checked_mul_int(u64::try_from(k).ok()?)
    }

    /// The state of `robot` at sampling instant `k`.
    pub fn state_at(&self, robot: RobotId, k: usize) -> &[f64] {
        &self.robots[robot.0].states[k * self.samples_per_period]
    }
}

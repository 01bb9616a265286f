//! What a closed-loop run records: per agent and output time the real and
//! nominal states, the applied and nominal inputs and the disturbance; per
//! agent and sampling period how its DFHOCP solve ended.

use std::time::Duration;

use super::stale::StaleRead;
use crate::nmpc::SolveStatus;

/// One DFHOCP solve of one agent at one sampling time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolveRecord {
    /// The period `k` (`t_k = k h`).
    pub period: usize,
    /// How the solver ended.
    pub status: SolveStatus,
    /// Whether the shifted previous solution was applied instead (the solve
    /// did not converge to a feasible point).
    pub fallback: bool,
    /// Whether the neighbours' trajectories did not arrive before the
    /// deadline (a distributed run, [`super::run_agent`]): no solve ran, the
    /// fallback was applied; the status is then `MaxIterations` with zero
    /// iterations (the time budget ran out before the first), the cost and
    /// violation NaN.
    pub late: bool,
    /// Wall-clock time of the solve, as the solver measured it.
    pub solve_time: Duration,
    /// Cost (4.17a) of the solver's inputs.
    pub cost: f64,
    /// Inner iterations.
    pub inner_iterations: usize,
    /// Largest constraint violation of the solver's inputs (independent check).
    pub violation: f64,
}

impl SolveRecord {
    /// Period `period` without a solve: late, the fallback applied (see
    /// [`SolveRecord::late`]).
    pub fn late_fallback(period: usize) -> SolveRecord {
        SolveRecord {
            period,
            status: SolveStatus::MaxIterations,
            fallback: true,
            late: true,
            solve_time: Duration::ZERO,
            cost: f64::NAN,
            inner_iterations: 0,
            violation: f64::NAN,
        }
    }
}

/// The signals of one agent at the output times [`Trace::times`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AgentTrace {
    /// Real states `x_i(t)`.
    pub states: Vec<Vec<f64>>,
    /// Nominal states `x̄_i(t)`.
    pub nominal: Vec<Vec<f64>>,
    /// Applied inputs `u_i(t) = ū_i + κ_i` (4.8); at a sampling time the
    /// value of the period that ends there.
    pub inputs: Vec<Vec<f64>>,
    /// Nominal inputs `ū_i(t)` (piecewise constant).
    pub nominal_inputs: Vec<Vec<f64>>,
    /// The disturbance `δ_i` that acted.
    pub disturbances: Vec<Vec<f64>>,
    /// One record per sampling period.
    pub solves: Vec<SolveRecord>,
    /// The neighbour predictions read older than the sequential procedure
    /// reads them (lost or delayed messages), with the distance margin
    /// they got ([`super::stale`]).
    pub stale: Vec<StaleRead>,
    /// Per sampling period `k`, the trajectory published after it: the
    /// positions of the nominal state `x̄_i(t_k + s h)`, `s = 0, …, N`,
    /// `(N + 1) × p` values (Section 4.3.2; the fallback's shifted
    /// trajectory when the period fell back).
    pub predicted: Vec<Vec<f64>>,
}

impl AgentTrace {
    /// How many periods used the fallback.
    pub fn fallbacks(&self) -> usize {
        self.solves.iter().filter(|s| s.fallback).count()
    }
}

/// A closed-loop run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    /// Output times, ascending from 0, every `h / outputs_per_period`.
    pub times: Vec<f64>,
    /// The sampling times `t_k` at which DFHOCPs were solved.
    pub sampling_times: Vec<f64>,
    /// One trace per agent, in priority order.
    pub agents: Vec<AgentTrace>,
    /// Trajectories published on the transport.
    pub messages: u64,
}

//! Algorithm 1 for a team under the sequential priority procedure of
//! Section 4.3.2.
//!
//! * Step 0: `x̄_i(0) = x_i(0)`; every agent announces its initial position
//!   held over the horizon (before the first solve there is no prediction).
//! * Step 1, in priority order `i = 1, …, N`: agent `i` reads each
//!   neighbour's latest trajectory — the one computed in this period by a
//!   neighbour of higher priority, the previous one shifted by a period for
//!   the others — solves its DFHOCP (4.17) from `x̄_i(t_k)` and publishes
//!   its predicted positions. `u_i = ū_i(t_k) + κ_i(x_i, x̄_i)` (4.8).
//! * Steps 2-3: over `[t_k, t_{k+1})` the real state follows
//!   `ẋ_i = f_i(x_i, u_i) + δ_i(t, x_i)` and the nominal state
//!   `ẋ̄_i = f_i(x̄_i, ū_i(t_k))`, integrated together by Dormand–Prince
//!   5(4) ([`dynamics::Dopri5`], adaptive, landing exactly on the output
//!   times). With [`FeedbackUpdate::Continuous`] `κ_i` is evaluated on the
//!   current states inside the integration (Lemma 4.1 is a continuous-time
//!   statement); with [`FeedbackUpdate::Sampled`] it is held at its value
//!   at `t_k`, as Algorithm 1 reads literally.
//! * Step 4: `t_k ← t_{k+1}`.
//!
//! Fallback: a solve that does not end `Converged` (infeasible, iteration
//! budget, non-finite) at `k > 0` is replaced by the previous solution
//! shifted by one period (its last input repeated), re-simulated from
//! `x̄_i(t_k)` to give the trajectory published; it is recorded as a
//! fallback and the next solve starts from it. At `k = 0` there is nothing
//! to fall back on: the run stops with [`LoopError::InitialInfeasible`]. A
//! fallback whose nominal state leaves the tightened state set at `t_{k+1}`
//! is not applied: the run stops with [`LoopError::FallbackLeavesTube`] (the
//! condition is argued in [`super::fallback`]).
//!
//! [`run_agent`] runs the same steps for one agent alone, for a team whose
//! agents run in separate processes: before each solve a [`Rendezvous`]
//! waits for the neighbours' trajectories the sequential procedure reads;
//! when they are late the period falls back as above without solving.

use std::convert::Infallible;

use dynamics::{Dopri5, Model, Stepping, System};

use super::agent::{Agent, Link, Team};
use super::error::LoopError;
use super::fallback::predict;
use super::stale::{growth, overdue, speed_bound, StaleRead};
use super::trace::{AgentTrace, SolveRecord, Trace};
use super::transport::{shifted_into, Transport};
use crate::nmpc::{
    solve, Cache, ConstraintId, Neighbour, Problem, SolveReport, SolveStatus, SolverSettings,
    WarmStart,
};

/// How the tube feedback `κ` enters over a sampling period.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum FeedbackUpdate {
    /// `κ(x(t), x̄(t))` at every instant (the setting of Lemma 4.1).
    #[default]
    Continuous,
    /// `κ(x(t_k), x̄(t_k))` held over the period (Algorithm 1, Step 2, read literally).
    Sampled,
}

/// Settings of a closed-loop run.
#[derive(Clone, Copy, Debug)]
pub struct LoopSettings {
    /// Sampling periods to run (duration `periods · h`).
    pub periods: usize,
    /// Output samples per period (at least 1).
    pub outputs_per_period: usize,
    /// The integrator of the real and nominal states (its stepping is set to exact).
    pub integrator: Dopri5,
    /// How `κ` enters.
    pub feedback: FeedbackUpdate,
    /// The DFHOCP solver's settings.
    pub solver: SolverSettings,
}

impl LoopSettings {
    /// `periods` periods, 10 outputs per period, Dopri5 with `rtol = 1e-9`,
    /// `atol = 1e-10`, continuous feedback, the solver's defaults.
    pub fn new(periods: usize) -> LoopSettings {
        LoopSettings {
            periods,
            outputs_per_period: 10,
            integrator: Dopri5 {
                rtol: 1e-9,
                atol: 1e-10,
                ..Dopri5::default()
            },
            feedback: FeedbackUpdate::Continuous,
            solver: SolverSettings::default(),
        }
    }
}

/// One agent's controller state: its solver cache, its current plan (the
/// inputs applied now and the shifted ones to fall back on), its buffers.
struct Controller {
    cache: Cache,
    plan: Vec<f64>,
    predicted: Vec<f64>,
    received: Vec<Vec<f64>>,
    /// The period of the prediction in each `received` buffer (`None`: the
    /// initial position held).
    heard: Vec<Option<usize>>,
    /// Each neighbour's speed bound `v̄_j` ([`speed_bound`]).
    speeds: Vec<Option<f64>>,
    /// The overdue predictions read so far.
    stale: Vec<StaleRead>,
    state: Vec<f64>,
    nominal: Vec<f64>,
    restart_from_plan: bool,
    /// Periods fallen back in a row so far.
    fallbacks_in_a_row: usize,
    /// How far a fallback's nominal state may cross the tightened state set
    /// (the solver's constraint tolerance).
    tolerance: f64,
}

impl Controller {
    /// Buffers for `agent`; until a neighbour's first message arrives, its
    /// trajectory is taken as its initial position held (what `team`'s
    /// Step 0 publishes, so a transport that loses it changes nothing).
    fn new<M: Model>(agent: &Agent<M>, team: &[Agent<M>], solver: SolverSettings) -> Controller {
        let data = agent.ocp.data();
        let rows = (data.horizon.steps + 1) * data.position.len();
        let held = |j: usize| -> Vec<f64> {
            let x0 = &team[j].initial;
            let position = &team[j].ocp.data().position;
            (0..=data.horizon.steps)
                .flat_map(|_| position.iter().map(|&c| x0[c]))
                .collect()
        };
        Controller {
            cache: Cache::new(&agent.ocp, agent.links.len(), solver),
            plan: vec![0.0; data.horizon.steps * agent.ocp.input_dim()],
            predicted: vec![0.0; rows],
            received: agent.links.iter().map(|l| held(l.neighbour)).collect(),
            heard: vec![None; agent.links.len()],
            speeds: agent
                .links
                .iter()
                .map(|l| speed_bound(&team[l.neighbour].model, &team[l.neighbour].ocp))
                .collect(),
            stale: Vec::new(),
            state: agent.initial.clone(),
            nominal: agent.initial.clone(),
            restart_from_plan: false,
            fallbacks_in_a_row: 0,
            tolerance: solver.constraint_tolerance,
        }
    }

    /// The position components of the nominal state, held over the horizon.
    fn hold_position<M: Model>(&mut self, agent: &Agent<M>) {
        let position = &agent.ocp.data().position;
        for row in self.predicted.chunks_mut(position.len().max(1)) {
            for (o, &c) in row.iter_mut().zip(position) {
                *o = self.nominal[c];
            }
        }
    }
}

/// Runs Algorithm 1 for `team` over `settings.periods` periods, exchanging
/// trajectories over `transport`.
///
/// Errors: [`LoopError::InitialInfeasible`] when an agent's DFHOCP has no
/// solution at `t = 0`; [`LoopError::Integration`] when a period cannot be
/// integrated.
pub fn run<M: Model, T: Transport>(
    team: &Team<M>,
    transport: &mut T,
    settings: &LoopSettings,
) -> Result<Trace, LoopError> {
    let agents = team.agents();
    let mut controllers: Vec<Controller> = agents
        .iter()
        .map(|a| Controller::new(a, agents, settings.solver))
        .collect();
    let h = agents.first().map_or(0.0, |a| a.ocp.data().horizon.step);
    let outputs = settings.outputs_per_period.max(1);
    let mut trace = Trace {
        agents: vec![AgentTrace::default(); agents.len()],
        ..Trace::default()
    };
    for (i, (a, c)) in agents.iter().zip(&mut controllers).enumerate() {
        c.hold_position(a);
        transport.publish(i, 0, &c.predicted);
    }
    let integrator = Dopri5 {
        stepping: Stepping::Exact,
        ..settings.integrator
    };
    progress::expect(Some(settings.periods as u64), "periods");
    for k in 0..settings.periods {
        let t_k = k as f64 * h;
        trace.sampling_times.push(t_k);
        for (i, c) in controllers.iter_mut().enumerate() {
            let record = step_agent(i, c, k, t_k, transport, agents)?;
            transport.publish(i, k, &c.predicted);
            trace.agents[i].predicted.push(c.predicted.clone());
            trace.agents[i].solves.push(record);
        }
        let times = period_times(k, h, outputs);
        for (i, (a, c)) in agents.iter().zip(&mut controllers).enumerate() {
            let span = (t_k, t_k + h);
            integrate_period(
                a,
                c,
                &integrator,
                settings.feedback,
                span,
                &times,
                &mut trace.agents[i],
            )?;
            shift_inputs(&mut c.plan, a.ocp.input_dim());
        }
        trace.times.extend(times);
        progress::advance(1);
    }
    for (t, c) in trace.agents.iter_mut().zip(&mut controllers) {
        t.stale = std::mem::take(&mut c.stale);
    }
    trace.messages = count_messages(&trace, agents.len());
    Ok(trace)
}

/// Whether the neighbours' trajectories a period needs arrived in time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arrival {
    /// Every trajectory the sequential procedure reads is there.
    Complete,
    /// The deadline passed first: the period falls back without solving.
    Late,
}

/// Where one agent of a distributed team meets the others (Section 4.3.2):
/// a [`Transport`] that can wait for the trajectories of a period.
pub trait Rendezvous: Transport {
    /// Blocks until agent `agent` can read, for period `period`, the
    /// trajectory of period `period` of each neighbour of higher priority
    /// and of period `period − 1` of each of lower priority (what [`run`]
    /// reads), or until a deadline. After it, [`Transport::latest`] must
    /// return exactly those trajectories (not newer ones), so that a
    /// fault-free distributed run equals [`run`].
    fn arrive(&mut self, agent: usize, period: usize) -> Arrival;
}

/// Where one agent's loop stands between two periods: what a new process
/// needs to resume it (a robot whose computer restarts).
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The next period to run.
    pub period: usize,
    /// The real state `x_i(t_period)`.
    pub state: Vec<f64>,
    /// The nominal state `x̄_i(t_period)`.
    pub nominal: Vec<f64>,
    /// The inputs from `t_period` on (the previous solution, shifted), `N × m`.
    pub plan: Vec<f64>,
}

/// Algorithm 1 for agent `index` of `team` alone: the steps of [`run`] for
/// that agent, its plant simulated here, its neighbours' trajectories read
/// from `transport` after [`Rendezvous::arrive`]. A late period at `k > 0`
/// applies the fallback without solving and is recorded with
/// [`SolveRecord::late`]; at `k = 0` there is nothing to fall back on, the
/// solve runs on the neighbours' initial positions held.
///
/// Returns the output times and the agent's trace. Errors as [`run`].
///
/// # Panics
/// When `index` is not an agent of `team`.
pub fn run_agent<M: Model, T: Rendezvous>(
    team: &Team<M>,
    index: usize,
    transport: &mut T,
    settings: &LoopSettings,
) -> Result<(Vec<f64>, AgentTrace), LoopError> {
    run_agent_from(team, index, transport, settings, None, |_, _, _| {})
}

/// [`run_agent`] from `from` (its period, states and plan; `None`: from
/// `t = 0`), calling `after` at the end of every period with the checkpoint
/// to resume from, the trace so far (of the periods run here) and the
/// period's output times. A resumed
/// loop warm-starts its first solve from the checkpoint's plan and falls
/// back on it; its neighbours' trajectories are unknown until they arrive
/// (read as their initial positions held, overdue: see [`super::stale`]).
///
/// Errors as [`run`], and [`LoopError::Team`] for a checkpoint whose
/// dimensions are not the agent's.
///
/// # Panics
/// When `index` is not an agent of `team`.
pub fn run_agent_from<M: Model, T: Rendezvous>(
    team: &Team<M>,
    index: usize,
    transport: &mut T,
    settings: &LoopSettings,
    from: Option<&Checkpoint>,
    mut after: impl FnMut(&Checkpoint, &AgentTrace, &[f64]),
) -> Result<(Vec<f64>, AgentTrace), LoopError> {
    let agents = team.agents();
    let agent = &agents[index];
    let mut c = Controller::new(agent, agents, settings.solver);
    let first = match from {
        Some(checkpoint) => resume(agent, &mut c, checkpoint)?,
        None => 0,
    };
    c.hold_position(agent);
    let h = agent.ocp.data().horizon.step;
    let outputs = settings.outputs_per_period.max(1);
    let integrator = Dopri5 {
        stepping: Stepping::Exact,
        ..settings.integrator
    };
    let (mut times, mut trace) = (Vec::new(), AgentTrace::default());
    for k in first..settings.periods {
        let t_k = k as f64 * h;
        let arrival = transport.arrive(index, k);
        let record = if arrival == Arrival::Late && k > 0 {
            fall_back(agent, &mut c, k, t_k, agents)?
        } else {
            step_agent(index, &mut c, k, t_k, transport, agents)?
        };
        transport.publish(index, k, &c.predicted);
        trace.predicted.push(c.predicted.clone());
        trace.solves.push(record);
        let period = period_times(k, h, outputs);
        let span = (t_k, t_k + h);
        integrate_period(
            agent,
            &mut c,
            &integrator,
            settings.feedback,
            span,
            &period,
            &mut trace,
        )?;
        shift_inputs(&mut c.plan, agent.ocp.input_dim());
        trace.stale.append(&mut c.stale);
        let checkpoint = Checkpoint {
            period: k + 1,
            state: c.state.clone(),
            nominal: c.nominal.clone(),
            plan: c.plan.clone(),
        };
        after(&checkpoint, &trace, &period);
        times.extend(period);
    }
    Ok((times, trace))
}

/// Puts `checkpoint` into `c`; returns its period.
fn resume<M: Model>(
    agent: &Agent<M>,
    c: &mut Controller,
    checkpoint: &Checkpoint,
) -> Result<usize, LoopError> {
    let fits = checkpoint.state.len() == c.state.len()
        && checkpoint.nominal.len() == c.nominal.len()
        && checkpoint.plan.len() == c.plan.len();
    if !fits {
        return Err(LoopError::Team {
            agent: agent.label.clone(),
            what: format!(
                "a checkpoint of {} states, {} nominal states and {} plan values for an agent of {}, {} and {}",
                checkpoint.state.len(),
                checkpoint.nominal.len(),
                checkpoint.plan.len(),
                c.state.len(),
                c.nominal.len(),
                c.plan.len()
            ),
        });
    }
    c.state.clone_from(&checkpoint.state);
    c.nominal.clone_from(&checkpoint.nominal);
    c.plan.clone_from(&checkpoint.plan);
    c.restart_from_plan = true;
    Ok(checkpoint.period)
}

/// The output times of period `k`: `t_k + j h / outputs`, `j` from 1 (from 0
/// at `k = 0`) to `outputs`.
pub fn period_times(k: usize, h: f64, outputs: usize) -> Vec<f64> {
    let t_k = k as f64 * h;
    let outputs = outputs.max(1);
    (usize::from(k > 0)..=outputs)
        .map(|j| t_k + h * j as f64 / outputs as f64)
        .collect()
}

/// A period without a solve: the fallback of Chapter 4 ([`apply_fallback`]).
fn fall_back<M: Model>(
    agent: &Agent<M>,
    c: &mut Controller,
    k: usize,
    t_k: f64,
    team: &[Agent<M>],
) -> Result<SolveRecord, LoopError> {
    apply_fallback(agent, c, k, t_k, team)?;
    Ok(SolveRecord::late_fallback(k))
}

/// The shifted previous plan, re-simulated from `x̄_i(t_k)` to give the
/// trajectory published, if its nominal state stays in the tightened state
/// set at `t_{k+1}` ([`super::fallback`]); the next solve starts from it.
fn apply_fallback<M: Model>(
    agent: &Agent<M>,
    c: &mut Controller,
    k: usize,
    t_k: f64,
    team: &[Agent<M>],
) -> Result<(), LoopError> {
    c.restart_from_plan = true;
    c.fallbacks_in_a_row += 1;
    let exit = predict(
        agent,
        &c.nominal,
        &c.plan,
        t_k,
        c.tolerance,
        &mut c.predicted,
    );
    match exit {
        None => Ok(()),
        Some(exit) => Err(LoopError::FallbackLeavesTube {
            agent: agent.label.clone(),
            period: k,
            in_a_row: c.fallbacks_in_a_row,
            constraint: describe(exit.constraint, &agent.links, team),
            amount: exit.amount,
        }),
    }
}

/// The number of publications: one per agent at Step 0 and one per solve.
fn count_messages(trace: &Trace, agents: usize) -> u64 {
    (agents + trace.agents.iter().map(|a| a.solves.len()).sum::<usize>()) as u64
}

/// Step 1 for agent `index`: read the neighbours (an overdue prediction
/// shifted, the distances changed by the rule of [`super::stale`]), solve,
/// fall back if needed (also, without solving, when an overdue neighbour's
/// speed is unbounded).
fn step_agent<M: Model, T: Transport>(
    index: usize,
    c: &mut Controller,
    k: usize,
    t_k: f64,
    transport: &T,
    team: &[Agent<M>],
) -> Result<SolveRecord, LoopError> {
    let agent = &team[index];
    let dim = agent.ocp.data().position.len();
    let h = agent.ocp.data().horizon.step;
    for ((link, buffer), heard) in agent.links.iter().zip(&mut c.received).zip(&mut c.heard) {
        if let Some(message) = transport.latest(link.neighbour) {
            shifted_into(message, k, dim, buffer);
            *heard = Some(message.period);
        }
    }
    let mut grown = Vec::with_capacity(agent.links.len());
    for (n, link) in agent.links.iter().enumerate() {
        let late = overdue(index, link.neighbour, k, c.heard[n]);
        let g = growth(late, h, c.speeds[n]);
        if late > 0 {
            c.stale.push(StaleRead {
                period: k,
                neighbour: link.neighbour,
                overdue: late,
                growth: g,
            });
        }
        grown.push(g);
    }
    if grown.iter().any(|g| g.is_infinite()) && k > 0 {
        return fall_back(agent, c, k, t_k, team);
    }
    let neighbours: Vec<Neighbour<'_>> = agent
        .links
        .iter()
        .zip(&c.received)
        .zip(&grown)
        .map(|((link, positions), &g)| Neighbour {
            positions,
            min_distance: link.min_distance.map(|d| d + g),
            max_distance: link.max_distance.map(|d| d - g),
        })
        .collect();
    let problem = Problem {
        model: &agent.model,
        ocp: &agent.ocp,
        t0: t_k,
        x0: &c.nominal,
        neighbours: &neighbours,
    };
    let warm = if k == 0 {
        WarmStart::Cold
    } else if c.restart_from_plan {
        WarmStart::Inputs(&c.plan)
    } else {
        WarmStart::Previous
    };
    let report = solve(&mut c.cache, &problem, warm);
    let converged = report.status == SolveStatus::Converged;
    if converged {
        c.plan.copy_from_slice(c.cache.inputs());
        c.cache.predicted_positions(&agent.ocp, &mut c.predicted);
        c.cache.shift();
        c.restart_from_plan = false;
        c.fallbacks_in_a_row = 0;
    } else if k == 0 {
        return Err(initial_infeasible(agent, &report, team));
    } else {
        apply_fallback(agent, c, k, t_k, team)?;
    }
    Ok(SolveRecord {
        period: k,
        status: report.status,
        fallback: !converged,
        late: false,
        solve_time: report.time,
        cost: report.cost,
        inner_iterations: report.inner_iterations,
        violation: report.violation.max,
    })
}

/// The error for a DFHOCP without solution at `t = 0`, naming the constraint.
fn initial_infeasible<M>(agent: &Agent<M>, report: &SolveReport, team: &[Agent<M>]) -> LoopError {
    let (worst, violation, status) = match report.status {
        SolveStatus::Infeasible { worst, violation } => (Some(worst), violation, "infeasible"),
        SolveStatus::MaxIterations => (
            report.violation.worst,
            report.violation.max,
            "iteration budget exhausted",
        ),
        _ => (
            report.violation.worst,
            report.violation.max,
            "non-finite values",
        ),
    };
    LoopError::InitialInfeasible {
        agent: agent.label.clone(),
        status: status.to_string(),
        constraint: worst.map_or_else(
            || "no constraint".to_string(),
            |w| describe(w, &agent.links, team),
        ),
        violation,
    }
}

/// A constraint of agent `links`' DFHOCP in words, components from 1 and
/// neighbours by label.
pub(crate) fn describe<M>(id: ConstraintId, links: &[Link], team: &[Agent<M>]) -> String {
    let label = |n: usize| {
        links
            .get(n)
            .and_then(|l| team.get(l.neighbour))
            .map_or("?", |a| a.label.as_str())
    };
    match id {
        ConstraintId::InputLower { stage, component } => {
            format!("lower bound of input u_{} at step {stage}", component + 1)
        }
        ConstraintId::InputUpper { stage, component } => {
            format!("upper bound of input u_{} at step {stage}", component + 1)
        }
        ConstraintId::StateLower { stage, component } => {
            format!(
                "lower bound of the tightened state x_{} at step {stage}",
                component + 1
            )
        }
        ConstraintId::StateUpper { stage, component } => {
            format!(
                "upper bound of the tightened state x_{} at step {stage}",
                component + 1
            )
        }
        ConstraintId::Collision { stage, neighbour } => {
            format!(
                "collision distance to agent {} at step {stage}",
                label(neighbour)
            )
        }
        ConstraintId::Connectivity { stage, neighbour } => {
            format!(
                "connectivity distance to agent {} at step {stage}",
                label(neighbour)
            )
        }
        ConstraintId::Terminal => "terminal set (4.17d)".to_string(),
    }
}

/// `u_s ← u_{s+1}`, the last input repeated.
fn shift_inputs(plan: &mut [f64], m: usize) {
    if plan.len() > m {
        plan.copy_within(m.., 0);
        let len = plan.len();
        plan.copy_within(len - 2 * m..len - m, len - m);
    }
}

/// Real and nominal state side by side, `[x; x̄]`, over one period.
struct Joint<'a, M> {
    agent: &'a Agent<M>,
    nominal_input: &'a [f64],
    held: Option<Vec<f64>>,
    input: Vec<f64>,
    disturbance: Vec<f64>,
}

impl<M: Model> Joint<'_, M> {
    /// The applied input at real state `x` and nominal state `xb`.
    fn applied(&mut self, x: &[f64], xb: &[f64]) {
        match &self.held {
            Some(u) => self.input.copy_from_slice(u),
            None => self
                .agent
                .feedback
                .control(self.nominal_input, x, xb, &mut self.input),
        }
    }
}

impl<M: Model> System for Joint<'_, M> {
    type Error = Infallible;

    fn dim(&self) -> usize {
        2 * self.agent.model.state_dim()
    }

    fn rhs(&mut self, t: f64, z: &[f64], dz: &mut [f64]) {
        let n = self.agent.model.state_dim();
        let (x, xb) = z.split_at(n);
        self.applied(x, xb);
        let (dx, dxb) = dz.split_at_mut(n);
        self.agent.model.rhs(t, x, &self.input, dx);
        (self.agent.disturbance)(t, x, xb, &mut self.disturbance);
        for (d, w) in dx.iter_mut().zip(&self.disturbance) {
            *d += w;
        }
        self.agent.model.rhs(t, xb, self.nominal_input, dxb);
    }
}

/// Steps 2-3 for one agent over `span`, recording the signals at `times`.
fn integrate_period<M: Model>(
    agent: &Agent<M>,
    c: &mut Controller,
    integrator: &Dopri5,
    feedback: FeedbackUpdate,
    span: (f64, f64),
    times: &[f64],
    out: &mut AgentTrace,
) -> Result<(), LoopError> {
    let (n, m) = (agent.model.state_dim(), agent.model.input_dim());
    let nominal_input = c.plan[..m].to_vec();
    let held = (feedback == FeedbackUpdate::Sampled).then(|| {
        let mut u = vec![0.0; m];
        agent
            .feedback
            .control(&nominal_input, &c.state, &c.nominal, &mut u);
        u
    });
    let mut joint = Joint {
        agent,
        nominal_input: &nominal_input,
        held,
        input: vec![0.0; m],
        disturbance: vec![0.0; n],
    };
    let z0: Vec<f64> = c.state.iter().chain(&c.nominal).copied().collect();
    let mut samples: Vec<Vec<f64>> = Vec::with_capacity(times.len());
    let result = integrator.integrate(&mut joint, span.0, &z0, times, |_, z| {
        samples.push(z.to_vec())
    });
    result.map_err(|e| LoopError::Integration {
        agent: agent.label.clone(),
        from: span.0,
        to: span.1,
        message: e.to_string(),
    })?;
    for (&t, z) in times.iter().zip(&samples) {
        let (x, xb) = z.split_at(n);
        joint.applied(x, xb);
        (agent.disturbance)(t, x, xb, &mut joint.disturbance);
        out.states.push(x.to_vec());
        out.nominal.push(xb.to_vec());
        out.inputs.push(joint.input.clone());
        out.nominal_inputs.push(nominal_input.clone());
        out.disturbances.push(joint.disturbance.clone());
    }
    if let Some(z) = samples.last() {
        c.state.copy_from_slice(&z[..n]);
        c.nominal.copy_from_slice(&z[n..]);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shift_repeats_the_last_input() {
        let mut plan = vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        shift_inputs(&mut plan, 2);
        assert_eq!(plan, [3.0, 4.0, 5.0, 6.0, 5.0, 6.0]);
    }
}

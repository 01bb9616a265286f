//! `kind = "tube-nmpc"`: decentralized tube-based NMPC of uncertain agents
//! (thesis Chapter 4, App. D, App. E). See `docs/tube-nmpc.md` for every
//! key; in short:
//!
//! ```toml
//! kind = "tube-nmpc"
//! [simulation]   # sampling (h), duration, horizon (N), substeps, outputs_per_period, feedback, rtol, atol
//! [model]        # builtin = "section44" | "damped" | "auv-error" | ..., or f = [...], or field = [...] with g; w = [...]
//! [sets]         # state (W or X), velocity (App. D), input (U): boxes or balls
//! [tube]         # disturbance_bound, gain or radius, optional given constants (lipschitz = 2.5, ...)
//! [weights]      # q, r, p, terminal
//! [team]         # sensing, body_radius, connectivity, collision, position
//! [[agents]]     # initial, target, optional label, sensing, body_radius
//! [thesis]       # optional printed numbers to compare with
//! ```
//!
//! The file is read into `raw` types; `model` and `design` build the plant
//! and the offline tube design, `build` the team (DFHOCPs, neighbour sets,
//! coupling constraints); [`run`] runs Algorithm 1 and reports the
//! `outcome` with its `figures`.

mod animation;
mod build;
mod design;
mod figures;
pub(crate) mod model;
mod outcome;
pub(crate) mod raw;
mod roster;

pub use build::{dfhocp, OcpSpec};

use std::time::Instant;

use control::decentralized::{
    run as run_loop, run_agent_from, AgentTrace, Checkpoint, InProcess, LoopError, LoopSettings,
    Rendezvous, Team, Trace,
};
use dynamics::models::Plant;

use self::design::{Designs, Sets};
use self::model::Order;
use self::outcome::Outcome;
use self::raw::RawScenario;
use self::roster::Roster;
use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::Report;

/// A validated scenario.
struct Scenario {
    name: String,
    order: Order,
    sets: Sets,
    /// The design of `[model]` with `[tube]`.
    designs: Designs,
    /// Per agent, its own design when it has its own model or tube.
    own_designs: Vec<Option<Designs>>,
    team: Team<Plant>,
    roster: Roster,
    settings: LoopSettings,
    tolerance: f64,
    disturbance_bound: f64,
    notes: Vec<String>,
    /// The agents whose target lies outside the state set (a warning).
    targets_outside: Vec<usize>,
}

impl Scenario {
    /// The tube design agent `i` runs with.
    fn design(&self, i: usize) -> &control::tube::TubeDesign {
        self.own_designs[i]
            .as_ref()
            .map_or(&self.designs.used, |d| &d.used)
    }
}

/// Reads, validates, runs and reports a tube-NMPC scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let opened = Opened::open(source)?;
    let started = Instant::now();
    let mut transport = InProcess::new(opened.labels().len());
    progress::stage("closed loop (decentralized tube NMPC)");
    let trace = run_loop(
        &opened.scenario.team,
        &mut transport,
        &opened.scenario.settings,
    )
    .map_err(|e| opened.loop_error(source, &e))?;
    let wall = started.elapsed().as_secs_f64();
    opened.report(source, &trace, wall, options.write_files)
}

/// A validated scenario, for the distributed runs of `marmot agent` and
/// `marmot deploy`: one agent's loop, and the report of a whole trace
/// assembled from the agents' parts (the same report as [`run`]).
pub(crate) struct Opened {
    raw: RawScenario,
    scenario: Scenario,
}

impl Opened {
    /// Reads and validates the scenario, which must be of this kind.
    pub(crate) fn open(source: &Source) -> Result<Opened, Located> {
        let header: toml::Table = source.toml()?;
        let kind = header.get("kind").and_then(toml::Value::as_str);
        if kind != Some("tube-nmpc") {
            return Err(source.error(format!(
                "`kind = {}`: only tube-nmpc scenarios run as one process per robot",
                kind.unwrap_or("(missing)")
            )));
        }
        let raw: RawScenario = source.toml()?;
        let scenario = build::build(source, &raw)?;
        Ok(Opened { raw, scenario })
    }

    /// The agents' labels, in priority order.
    pub(crate) fn labels(&self) -> &[String] {
        &self.scenario.roster.labels
    }

    /// The neighbour sets `N_i` (Section 4.2.2).
    pub(crate) fn neighbours(&self) -> &[Vec<usize>] {
        &self.scenario.roster.neighbours
    }

    /// Position components.
    pub(crate) fn position_dim(&self) -> usize {
        self.scenario.roster.position.len()
    }

    /// The sampling period `h`.
    pub(crate) fn step(&self) -> f64 {
        self.scenario
            .team
            .agents()
            .first()
            .map_or(0.0, |a| a.ocp.data().horizon.step)
    }

    /// Sampling periods of the run.
    pub(crate) fn periods(&self) -> usize {
        self.scenario.settings.periods
    }

    /// Runs agent `i` alone over `transport`, from `from` (a restart) or
    /// from `t = 0`, calling `after` at the end of every period
    /// ([`control::decentralized::run_agent_from`]).
    pub(crate) fn run_agent<T: Rendezvous>(
        &self,
        source: &Source,
        i: usize,
        transport: &mut T,
        from: Option<&Checkpoint>,
        after: impl FnMut(&Checkpoint, &AgentTrace, &[f64]),
    ) -> Result<(Vec<f64>, AgentTrace), Located> {
        let (team, settings) = (&self.scenario.team, &self.scenario.settings);
        run_agent_from(team, i, transport, settings, from, after)
            .map_err(|e| self.loop_error(source, &e))
    }

    /// Horizon steps `N`.
    pub(crate) fn horizon_steps(&self) -> usize {
        self.scenario
            .team
            .agents()
            .first()
            .map_or(0, |a| a.ocp.data().horizon.steps)
    }

    /// Output samples per period.
    pub(crate) fn outputs_per_period(&self) -> usize {
        self.scenario.settings.outputs_per_period
    }

    /// The report of a finished run, as `marmot run` writes it.
    pub(crate) fn report(
        &self,
        source: &Source,
        trace: &Trace,
        wall: f64,
        write_files: bool,
    ) -> Result<Report, Located> {
        let outcome = Outcome::new(&self.scenario, trace, self.raw.thesis.as_ref(), wall);
        let mut report = outcome.report(self.raw.description.as_deref());
        if write_files {
            report.files = outcome.files().map_err(|e| source.error(e.to_string()))?;
            report.animation = Some(outcome.animation());
        }
        Ok(report)
    }

    /// A loop error, located at the agent it names.
    fn loop_error(&self, source: &Source, e: &LoopError) -> Located {
        let roster = &self.scenario.roster;
        let span = match e {
            LoopError::InitialInfeasible { agent, .. }
            | LoopError::FallbackLeavesTube { agent, .. }
            | LoopError::Integration { agent, .. } => roster
                .labels
                .iter()
                .position(|l| l == agent)
                .map(|i| roster.spans[i].clone()),
            LoopError::Team { .. } => None,
        };
        match span {
            Some(span) => source.error_at(span, e.to_string()),
            None => source.error(e.to_string()),
        }
    }
}

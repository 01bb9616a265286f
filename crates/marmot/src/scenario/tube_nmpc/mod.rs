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

use std::time::Instant;

use control::decentralized::{run as run_loop, InProcess, LoopError, LoopSettings, Team};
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
    let raw: RawScenario = source.toml()?;
    let scenario = build::build(source, &raw)?;
    let started = Instant::now();
    let mut transport = InProcess::new(scenario.roster.labels.len());
    let trace = run_loop(&scenario.team, &mut transport, &scenario.settings).map_err(|e| {
        let span = match &e {
            LoopError::InitialInfeasible { agent, .. } | LoopError::Integration { agent, .. } => {
                scenario
                    .roster
                    .labels
                    .iter()
                    .position(|l| l == agent)
                    .map(|i| scenario.roster.spans[i].clone())
            }
            LoopError::Team { .. } => None,
        };
        match span {
            Some(span) => source.error_at(span, e.to_string()),
            None => source.error(e.to_string()),
        }
    })?;
    let wall = started.elapsed().as_secs_f64();
    let outcome = Outcome::new(&scenario, &trace, raw.thesis.as_ref(), wall);
    let mut report = outcome.report(raw.description.as_deref());
    if options.write_files {
        report.files = outcome.files().map_err(|e| source.error(e.to_string()))?;
        report.animation = Some(outcome.animation());
    }
    Ok(report)
}

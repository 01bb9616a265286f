//! `kind = "formation"`: prescribed-performance formation control of rigid
//! bodies (thesis Chapter 3), simulated on random plants and verified against
//! Theorem 3.1. See `docs/formation.md` for every key; in short:
//!
//! ```toml
//! kind = "formation"
//! [simulation]                       # duration, output_rate, rtol, atol, integrator, ...
//! duration = 10.0
//! [plant]                            # ranges drawn from `seed`, or explicit `bodies`
//! seed = 2019
//! [team]                             # agents (position, orientation), radius, sensing, edges
//! agents = [{ position = [0, 0, 0] }, { position = [2, 2, 2] }]
//! [formation]                        # d_des, q_des (numbers or "pi/4"), optional d_col, d_con, C_col, C_con
//! d_des = 2.5
//! [performance]                      # rho_p_inf, l_p, rho_q0, rho_q_inf, l_q
//! [velocity]                         # rho0 (a number, or { times, plus }), rho_inf, l
//! [control]                          # gamma
//! ```
//!
//! The file is read into `raw` types, and `build` validates them into a
//! `Scenario` (agents from `team`, edges and their constants from `graph`,
//! file positions for errors in `spans`); [`run`] simulates and verifies it,
//! then reports the `outcome` with its `figures`.

mod animation;
mod build;
mod figures;
mod graph;
mod outcome;
mod raw;
mod spans;
mod team;

use std::time::Instant;

use control::formation::{simulate, verify, Integrator, Problem};
use dynamics::RigidBody;

use self::outcome::Outcome;
use self::raw::RawScenario;
use super::RunOptions;
use crate::input::{Located, Source};
use crate::report::Report;

/// A validated scenario: the problem, the plant, the solver settings.
struct Scenario {
    name: String,
    problem: Problem,
    bodies: Vec<RigidBody>,
    solver: Integrator,
    outputs: Vec<f64>,
    radii: Vec<f64>,
    bound: f64,
    notes: Vec<String>,
}

/// Reads, validates, simulates, verifies and reports a formation scenario.
pub fn run(source: &Source, options: RunOptions) -> Result<Report, Located> {
    let raw: RawScenario = source.toml()?;
    let (scenario, spans) = build::build(source, &raw)?;
    let formation = scenario
        .problem
        .validate()
        .map_err(|errors| spans::invalid(source, &spans, &errors))?;
    let started = Instant::now();
    progress::stage("simulating the closed loop (3.12)");
    let result = simulate(
        &formation,
        &scenario.bodies,
        &scenario.problem.initial_state(),
        scenario.solver,
        &scenario.outputs,
        scenario.problem.pitch_margin,
    );
    let wall = started.elapsed().as_secs_f64();
    let (trace, stopped) = match result {
        Ok(trace) => (trace, None),
        Err(e) => (e.trace.clone(), Some(e.to_string())),
    };
    let rho_v: Vec<_> = formation.agents().iter().map(|a| a.rho_v).collect();
    progress::stage("verifying Theorem 3.1's envelopes");
    let check = verify(
        scenario.problem.graph.edges(),
        &scenario.problem.edges,
        &rho_v,
        &trace,
        scenario.bound,
    );
    let outcome = Outcome {
        scenario: &scenario,
        formation: &formation,
        trace: &trace,
        check: &check,
        stopped,
        wall,
    };
    let mut report = outcome.report(raw.description.as_deref());
    if let Some(seed) = raw.plant.get_ref().seed {
        report.facts.seeds.insert("plant.seed".into(), seed);
    }
    if let Some(team) = &raw.random_team {
        report
            .facts
            .seeds
            .insert("random_team.seed".into(), team.get_ref().seed);
    }
    if options.write_files && !trace.times.is_empty() {
        report.files = outcome.files().map_err(|e| source.error(e.to_string()))?;
        report.animation = outcome.animation();
    }
    Ok(report)
}

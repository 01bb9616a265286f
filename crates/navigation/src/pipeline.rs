//! The whole Chapter 7 flow (Fig. 7.1) as one call, from the transition
//! tables (Algorithm 2, computed by the caller) on: per-robot synthesis
//! (Section 7.3.3), Algorithm 3 with the caller's closed loop as executor,
//! and the independent checks of the final execution. Everything comes
//! back as one plain [`Outcome`], which a binary prints as it likes
//! ([`Outcome::summary`] is a text rendering).

use std::fmt::Write as _;

use dynamics::Model;
use mitl::tba::Limits;
use mitl::{Semantics, Time};

use crate::algorithm3::{algorithm3, Algorithm3Report, Algorithm3Settings, RelaxScope, Treatment};
use crate::error::NavError;
use crate::robot::Team;
use crate::route::Route;
use crate::synthesis::{synthesize, PlanStatus, RobotPlan, SynthesisSettings};
use crate::table::TransitionTable;
use crate::trace::Execution;
use crate::verify::{verify, Verification, VerifySettings};

/// The settings of the flow.
#[derive(Clone, Copy, Debug)]
pub struct PipelineSettings {
    /// The reading of the temporal operators, for planning and checking.
    pub semantics: Semantics,
    /// The dwell time of waiting self-loops in the WTS (`None`: Def. 7.3).
    pub dwell: Option<Time>,
    /// Algorithm 3's re-planning rounds before relaxing.
    pub replan_rounds: usize,
    /// Whose manoeuvre times make `max_i`.
    pub relax_scope: RelaxScope,
    /// Bounds on each formula's automaton.
    pub limits: Limits,
    /// The most states of a product or search.
    pub max_states: usize,
    /// The most bytes of one robot's product and search.
    pub max_bytes: usize,
    /// Planning threads.
    pub threads: usize,
    /// Slack of the geometric checks.
    pub tolerance: f64,
}

impl Default for PipelineSettings {
    fn default() -> PipelineSettings {
        let s = SynthesisSettings::default();
        let a = Algorithm3Settings::default();
        PipelineSettings {
            semantics: s.semantics,
            dwell: s.dwell,
            replan_rounds: a.max_rounds,
            relax_scope: a.scope,
            limits: s.limits,
            max_states: s.max_states,
            max_bytes: s.max_bytes,
            threads: s.threads,
            tolerance: 0.0,
        }
    }
}

impl PipelineSettings {
    /// The synthesis part.
    pub fn synthesis(&self) -> SynthesisSettings {
        SynthesisSettings {
            semantics: self.semantics,
            limits: self.limits,
            max_states: self.max_states,
            max_bytes: self.max_bytes,
            dwell: self.dwell,
            threads: self.threads,
        }
    }
}

/// What the flow produced.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The transition tables used, one per class.
    pub tables: Vec<TransitionTable>,
    /// The first plan of every robot (before Algorithm 3).
    pub plans: Vec<RobotPlan>,
    /// Algorithm 3: rounds, clusters, manoeuvres, per-robot treatment, the
    /// final plans, routes and execution.
    pub algorithm3: Algorithm3Report,
    /// The checks of the final execution.
    pub verification: Verification,
}

impl Outcome {
    /// The final execution.
    pub fn execution(&self) -> &Execution {
        &self.algorithm3.execution
    }

    /// Every robot planned and the final execution passes every check.
    pub fn passed(&self) -> bool {
        self.verification.passed()
            && self
                .algorithm3
                .robots
                .iter()
                .all(|r| !matches!(r.treatment, Treatment::Unplanned(_)))
    }

    /// A text report: plans, Algorithm 3, checks.
    pub fn summary<M: Model>(&self, team: &Team<M>) -> String {
        let mut out = String::new();
        let roi = |z: crate::RoiId| team.workspace().roi(z).name.clone();
        let _ = writeln!(out, "plans (Def. 7.3, one product per robot):");
        for p in &self.plans {
            let name = &team.robot(p.robot).name;
            let size = format!(
                "WTS {}/{}, TBA {} locations {} clocks, product {} states, {:.1} ms",
                p.wts_states,
                p.wts_transitions,
                p.tba_locations,
                p.tba_clocks,
                p.product_states,
                p.time.as_secs_f64() * 1e3
            );
            match &p.status {
                PlanStatus::Planned { route, .. } => {
                    let visits: Vec<String> = route
                        .visits
                        .iter()
                        .zip(&route.times)
                        .map(|(z, t)| format!("{}@{t}", roi(*z)))
                        .collect();
                    let _ = writeln!(
                        out,
                        "  {name}: {} (cycle from {}, period {}) [{size}]",
                        visits.join(" "),
                        route.cycle_start,
                        route.period
                    );
                }
                PlanStatus::Unsatisfiable(lack) => {
                    let missing: Vec<String> = lack.unreachable.iter().map(|z| roi(*z)).collect();
                    let _ = writeln!(
                        out,
                        "  {name}: unsatisfiable on its WTS (unreachable RoI: {}; atoms missing: {}) [{size}]",
                        missing.join(", "),
                        lack.missing_atoms.join(", ")
                    );
                }
            }
        }
        let a3 = &self.algorithm3;
        let _ = writeln!(out, "Algorithm 3: {} execution(s)", a3.rounds.len());
        for c in &a3.clusters {
            let names: Vec<&str> = c.iter().map(|id| team.robot(*id).name.as_str()).collect();
            let _ = writeln!(out, "  cluster: {}", names.join(", "));
        }
        for m in &a3.maneuvers {
            let _ = writeln!(
                out,
                "  round {}: {} leg {} {} -> {}: planned {}, measured {} periods ({:+})",
                m.round,
                team.robot(m.robot).name,
                m.leg,
                roi(m.from),
                roi(m.to),
                m.planned,
                m.measured,
                m.difference()
            );
        }
        for r in &a3.robots {
            let name = &team.robot(r.robot).name;
            let what = match &r.treatment {
                Treatment::Kept => "kept".to_string(),
                Treatment::Replanned { rounds } => format!("re-planned ({rounds} round(s))"),
                Treatment::Relaxed {
                    original,
                    relaxed,
                    max,
                } => format!("relaxed by {max}: `{original}` -> `{relaxed}`"),
                Treatment::Failed {
                    original,
                    relaxed,
                    relaxed_verdict,
                    max,
                } => format!(
                    "failed: {} on φ, {} on `{relaxed}` (relaxed by {max})",
                    original.name(),
                    relaxed_verdict.name()
                ),
                Treatment::Unplanned(_) => "not planned (unsatisfiable), stayed".to_string(),
            };
            let late = r.maneuver_time.map_or("-".to_string(), |t| t.to_string());
            let _ = writeln!(out, "  {name}: {what}; T_maneuver = {late}");
        }
        let v = &self.verification;
        let _ = writeln!(
            out,
            "checks: {}",
            if v.passed() { "passed" } else { "FAILED" }
        );
        if let Some(c) = v.closest {
            let _ = writeln!(
                out,
                "  closest pair: {} and {}, {:.4} (radii {:.4}) at t = {:.3} s",
                team.robot(c.robot).name,
                team.robot(c.other).name,
                c.distance,
                c.radii,
                c.time
            );
        }
        for f in &v.failures {
            let _ = writeln!(out, "  {f}");
        }
        out
    }
}

/// Runs the flow: [`synthesize`] every robot on `tables`, [`algorithm3`]
/// with `execute`, and [`verify`] the final execution against `φ_i` and
/// any `φ̄_i`.
///
/// # Errors
/// Whatever the steps return ([`NavError`]); an unsatisfiable task, a
/// failed check or a relaxed formula are results, in the [`Outcome`].
pub fn run<M, E>(
    team: &Team<M>,
    tables: Vec<TransitionTable>,
    execute: E,
    settings: &PipelineSettings,
) -> Result<Outcome, NavError>
where
    M: Model,
    E: FnMut(&[Route]) -> Result<Execution, NavError>,
{
    let synthesis = settings.synthesis();
    progress::stage("plans (Section 7.3.3)");
    let plans = synthesize(team, &tables, &synthesis)?;
    let report = algorithm3(
        team,
        &tables,
        plans.clone(),
        execute,
        &synthesis,
        &Algorithm3Settings {
            max_rounds: settings.replan_rounds,
            scope: settings.relax_scope,
        },
    )?;
    let verification = verify(
        team,
        &report.execution,
        &report.relaxed(),
        &VerifySettings {
            semantics: settings.semantics,
            tolerance: settings.tolerance,
        },
    )?;
    Ok(Outcome {
        tables,
        plans,
        algorithm3: report,
        verification,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fixture;
    use crate::ids::RobotId;
    use crate::verify::Failure;

    #[test]
    fn the_flow_on_a_mock_loop_that_does_not_avoid_collisions() {
        let team = fixture::section_7_4();
        let table = fixture::full_table();
        let exec = |routes: &[Route]| {
            Ok(fixture::simulate(&table, routes, 200, |_, _, _, _| {
                (0, vec![])
            }))
        };
        let outcome = run(
            &team,
            vec![fixture::full_table()],
            exec,
            &PipelineSettings::default(),
        )
        .expect("outcome");
        assert!(outcome
            .algorithm3
            .robots
            .iter()
            .all(|r| r.treatment == Treatment::Kept));
        // The mock drives straight through other robots (a real closed loop
        // yields): robots 1 and 3 meet first, at t = 7; the checks see it.
        let collision = outcome.verification.failures.iter().find_map(|f| match f {
            Failure::Collision { robot, other, .. } => Some((*robot, *other)),
            _ => None,
        });
        assert_eq!(collision, Some((RobotId(0), RobotId(2))));
        assert!(!outcome.passed());
        let text = outcome.summary(&team);
        assert!(text.contains("robot1: R1@0 R3@18"), "{text}");
        assert!(text.contains("checks: FAILED"), "{text}");
        assert!(
            text.contains("robot 1 and robot 3 collide at t = 7.000 s"),
            "{text}"
        );
    }
}

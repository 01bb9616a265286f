//! The files of `--out DIR` for a navigation run (thesis Section 7.4): the
//! workspace with the executed trajectories (Figs. 7.5-7.7), each robot's
//! inputs against their bounds (Figs. 7.8-7.16), each robot's RoI visits
//! against the windows of its task, and the traces as CSV.
//!
//! | file | what |
//! |---|---|
//! | `workspace.svg` | every robot's trajectory over the RoI (Figs. 7.5-7.7 combined) |
//! | `workspace-<robot>.svg` | one robot's trajectory (one of Figs. 7.5-7.7) |
//! | `inputs-<robot>.svg` | one panel per input component (Figs. 7.8-7.16) |
//! | `timeline-<robot>.svg` | the observed word's atoms and the `F[a,b]` windows of `φ_i` (and `φ̄_i`) |
//! | `trajectories.csv` | time, each robot's position and input |
//! | `distances.csv` | time, each pair's clearance `‖x_i − x_j‖ − 𝔯_i − 𝔯_j`, their minimum |
//! | `tube.csv` | with a tube: time, each tubed robot's real state `x` and nominal state `x̄` |
//!
//! The maps are drawn only for a planar workspace.

mod animation;
mod inputs;
mod map;
mod timeline;
mod traces;

use dynamics::Model;
use navigation::algorithm3::Treatment;
use navigation::pipeline::Outcome;
use navigation::timed_run::{observed_run, ObservedRun};
use navigation::{Execution, Team};

pub(super) use self::animation::{animation, words};
use self::timeline::Relaxed;
use crate::report::figure::FigureError;
use crate::report::OutputFile;

/// Every figure and trace of `outcome`'s final execution (see the module
/// documentation for the names, relative to `--out DIR`).
///
/// # Errors
/// A figure that cannot be drawn ([`FigureError`]).
pub(super) fn files<M: Model>(
    team: &Team<M>,
    outcome: &Outcome,
) -> Result<Vec<OutputFile>, FigureError> {
    files_of(team, outcome.execution(), &relaxations(team, outcome))
}

/// `φ̄_i` and `max_i` of every robot whose formula Algorithm 3 relaxed
/// (whether or not `φ̄_i` then held), indexed by robot.
fn relaxations<M: Model>(team: &Team<M>, outcome: &Outcome) -> Vec<Option<Relaxed>> {
    let mut out = vec![None; team.robots().len()];
    for r in &outcome.algorithm3.robots {
        let relaxed = match &r.treatment {
            Treatment::Relaxed { relaxed, max, .. } | Treatment::Failed { relaxed, max, .. } => {
                Relaxed {
                    formula: relaxed.clone(),
                    by: *max,
                }
            }
            _ => continue,
        };
        if let Some(slot) = out.get_mut(r.robot.0) {
            *slot = Some(relaxed);
        }
    }
    out
}

/// [`files`] on an execution, with `φ̄_i` and `max_i` per robot where
/// Algorithm 3 relaxed `φ_i` (indexed by robot).
fn files_of<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    relaxed: &[Option<Relaxed>],
) -> Result<Vec<OutputFile>, FigureError> {
    // A robot without a timed run (Def. 7.1 needs a RoI at t = 0) has its
    // ball drawn at the start and the end only, and no timeline.
    let runs: Vec<Option<ObservedRun>> = team
        .robot_ids()
        .map(|id| observed_run(team, execution, id).ok())
        .collect();
    let mut files = Vec::new();
    if team.workspace().dim() == 2 {
        files.push(map::team_map(team, execution, &runs)?);
        for id in team.robot_ids() {
            files.push(map::robot_map(team, execution, &runs, id)?);
        }
    }
    for id in team.robot_ids() {
        files.extend(inputs::input_figure(team, execution, id)?);
    }
    for run in runs.iter().flatten() {
        let phi_bar = relaxed.get(run.robot.0).and_then(Option::as_ref);
        files.extend(timeline::visit_timeline(team, run, phi_bar)?);
    }
    files.push(traces::trajectories(team, execution));
    files.extend(traces::distances(team, execution));
    files.extend(traces::tube(team, execution));
    Ok(files)
}

/// A robot's name as a file-name part: letters, digits, `-`, `_` and `.`
/// kept, anything else (a `/`, a space) written `_`.
fn file_part(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.') {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;

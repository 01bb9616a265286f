//! The workspace with the executed trajectories, the analogue of the
//! thesis's Figs. 7.5-7.7: `W`, every RoI as a disc (unsafe ones in the
//! danger fill, named, their labels in the legend), each robot's path, its
//! start marked and its ball drawn at the start and at every RoI arrival of
//! its timed run (Def. 7.1).

use std::collections::BTreeSet;

use dynamics::Model;
use navigation::timed_run::ObservedRun;
use navigation::{Execution, RobotId, Team};

use super::file_part;
use crate::report::figure::FigureError;
use crate::report::plane::{circle, Mark, Plane, PlaneRegion, Track};
use crate::report::OutputFile;

/// `workspace.svg`: every robot (Figs. 7.5-7.7 combined).
pub(super) fn team_map<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    runs: &[Option<ObservedRun>],
) -> Result<OutputFile, FigureError> {
    let mut plane = workspace(team, "Executed trajectories (Figs. 7.5-7.7)".into());
    for id in team.robot_ids() {
        plane.tracks.extend(robot_tracks(team, execution, runs, id));
    }
    svg("workspace.svg".into(), &plane)
}

/// `workspace-<robot>.svg`: one robot's trajectory alone (one of
/// Figs. 7.5-7.7).
pub(super) fn robot_map<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    runs: &[Option<ObservedRun>],
    id: RobotId,
) -> Result<OutputFile, FigureError> {
    let name = &team.robot(id).name;
    let mut plane = workspace(team, format!("{name}: executed trajectory (Figs. 7.5-7.7)"));
    plane.tracks = robot_tracks(team, execution, runs, id);
    svg(format!("workspace-{}.svg", file_part(name)), &plane)
}

fn svg(name: String, plane: &Plane) -> Result<OutputFile, FigureError> {
    Ok(OutputFile {
        name: name.into(),
        contents: plane.to_svg()?,
    })
}

/// The map of `W` (outlined) with its RoI as named discs, without tracks.
fn workspace<M: Model>(team: &Team<M>, title: String) -> Plane {
    let ws = team.workspace();
    let (lo, hi) = (
        (ws.lower()[0], ws.lower()[1]),
        (ws.upper()[0], ws.upper()[1]),
    );
    let regions = ws
        .roi_ids()
        .map(|z| {
            let roi = ws.roi(z);
            let (c, p) = (&roi.centre, roi.radius);
            PlaneRegion {
                name: roi.name.clone(),
                legend: labels_of(team, z.0),
                lo: (c[0] - p, c[1] - p),
                hi: (c[0] + p, c[1] + p),
                round: true,
                unsafe_region: roi.unsafe_region,
            }
        })
        .collect();
    Plane {
        title,
        view: ((lo.0, hi.0), (lo.1, hi.1)),
        grid: vec![(lo, hi)],
        regions,
        tracks: Vec::new(),
    }
}

/// Every robot's labels of RoI `z` (7.4), together: `obs`, `mission13`.
fn labels_of<M: Model>(team: &Team<M>, z: usize) -> String {
    let all: BTreeSet<&str> = team
        .robots()
        .iter()
        .flat_map(|r| r.labels[z].iter().map(String::as_str))
        .collect();
    all.into_iter().collect::<Vec<_>>().join(" ")
}

/// A robot's path (labelled), its start (a dot) and its ball outlines.
fn robot_tracks<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    runs: &[Option<ObservedRun>],
    id: RobotId,
) -> Vec<Track> {
    let path = path(team, execution, id);
    let track = |label: String, mark, points| Track {
        label,
        colour: id.0,
        mark,
        points,
    };
    let radius = team.class_of(id).radius;
    let balls = ball_centres(team, execution, runs, id, &path)
        .into_iter()
        .map(|c| track(String::new(), Mark::Line, circle(c, radius)));
    let start = path
        .first()
        .map(|&p| track(String::new(), Mark::Dots, vec![p]));
    std::iter::once(track(team.robot(id).name.clone(), Mark::Line, path.clone()))
        .chain(balls)
        .chain(start)
        .collect()
}

/// The planar position of robot `id` at every output sample.
pub(super) fn path<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    id: RobotId,
) -> Vec<(f64, f64)> {
    let class = team.class_of(id);
    execution.robots.get(id.0).map_or_else(Vec::new, |trace| {
        trace
            .states
            .iter()
            .map(|x| {
                let p = class.position_of(x);
                (p[0], p[1])
            })
            .collect()
    })
}

/// Where the ball is drawn: the start and every RoI arrival of the timed
/// run, or without a run the start and the end of `path`.
fn ball_centres<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    runs: &[Option<ObservedRun>],
    id: RobotId,
    path: &[(f64, f64)],
) -> Vec<(f64, f64)> {
    let run = runs.get(id.0).and_then(Option::as_ref);
    let Some(run) = run else {
        return path
            .first()
            .into_iter()
            .chain(path.last())
            .copied()
            .collect();
    };
    let class = team.class_of(id);
    run.events
        .iter()
        .map(|e| {
            let p = class.position_of(execution.state_at(id, e.instant));
            (p[0], p[1])
        })
        .collect()
}

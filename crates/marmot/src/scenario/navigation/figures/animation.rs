//! The report page's animation of the final execution (Section 7.4): `W`
//! and its RoI (7.1), each robot's ball of radius `𝔯_i` moving along its
//! executed trajectory, the trajectory it predicted and published at the
//! last sampling instant (the DFHOCP's (7.8) `N + 1` positions, Sec. 7.3.3),
//! with a tube its ball of radius `r` around the nominal position (4.11),
//! links to the robots within its sensing radius `𝔡_i` (its neighbours
//! `N_i`, (7.3)); and the executed run's timed word (Def. 7.1) with the
//! verdict of `φ_i` (and of `φ̄_i`), drawn below them.

use dynamics::Model;
use navigation::pipeline::Outcome;
use navigation::{Execution, RobotId, Team, Tube};

use crate::report::animation::{links_within, Animation, Frame, Region, Robot, Shape};
use crate::report::word_timeline::Word;

/// The animation of `outcome`'s final execution; `None` unless the
/// workspace is planar.
pub(in crate::scenario::navigation) fn animation<M: Model>(
    team: &Team<M>,
    outcome: &Outcome,
    tubes: &[Option<Tube>],
) -> Option<Animation> {
    let ws = team.workspace();
    if ws.dim() != 2 {
        return None;
    }
    let (lo, hi) = (
        [ws.lower()[0], ws.lower()[1]],
        [ws.upper()[0], ws.upper()[1]],
    );
    let mut regions = vec![Region {
        name: String::new(),
        shape: Shape::Box { lo, hi },
        unsafe_region: false,
    }];
    regions.extend(ws.roi_ids().map(|z| {
        let roi = ws.roi(z);
        Region {
            name: roi.name.clone(),
            shape: Shape::Disc {
                centre: [roi.centre[0], roi.centre[1]],
                radius: roi.radius,
            },
            unsafe_region: roi.unsafe_region,
        }
    }));
    let execution = outcome.execution();
    let robots = team
        .robot_ids()
        .map(|id| Robot {
            tube: tube_radius(team, execution, tubes, id),
            ..Robot::new(id.0, team.robot(id).name.clone(), team.class_of(id).radius)
        })
        .collect();
    let plane = |id: RobotId, state: &[f64]| {
        let p = team.class_of(id).position_of(state);
        [p[0], p[1]]
    };
    let position = |id: RobotId, k: usize| {
        let state = execution.robots.get(id.0)?.states.get(k)?;
        Some(plane(id, state))
    };
    let nominal = |id: RobotId, k: usize| {
        let state = execution.robots.get(id.0)?.nominal_states.get(k)?;
        Some(plane(id, state))
    };
    let animation = Animation::sampled(
        [[lo[0], hi[0]], [lo[1], hi[1]]],
        regions,
        robots,
        execution.times.len(),
        |k| {
            let positions: Vec<[f64; 2]> = team
                .robot_ids()
                .map(|id| position(id, k).unwrap_or([f64::NAN; 2]))
                .collect();
            let links = links_within(&positions, |i| team.robots()[i].sensing);
            let tubed = execution
                .robots
                .iter()
                .any(|r| !r.nominal_states.is_empty());
            Frame {
                t: execution.times[k],
                positions,
                nominal: if tubed {
                    team.robot_ids()
                        .map(|id| nominal(id, k).unwrap_or([f64::NAN; 2]))
                        .collect()
                } else {
                    Vec::new()
                },
                predicted: team
                    .robot_ids()
                    .map(|id| predicted(team, execution, id, k))
                    .collect(),
                links,
            }
        },
    );
    Some(animation)
}

/// The executed run's timed word of each robot (Def. 7.1) with the verdict
/// of `φ_i`, and of `φ̄_i` when it was relaxed.
pub(in crate::scenario::navigation) fn words<M: Model>(
    team: &Team<M>,
    outcome: &Outcome,
) -> Vec<Word> {
    let mut words = Vec::new();
    for task in &outcome.verification.tasks {
        let robot = team.robot(task.robot);
        words.extend(Word::new(
            &robot.name,
            &task.run.word,
            &robot.formula,
            task.original.name(),
        ));
        if let Some((relaxed, verdict)) = &task.relaxed {
            let name = format!("{} (relaxed)", robot.name);
            words.extend(Word::new(&name, &task.run.word, relaxed, verdict.name()));
        }
    }
    words
}

/// The tube radius of robot `id`, when its class has a tube and its trace
/// the nominal states.
fn tube_radius<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    tubes: &[Option<Tube>],
    id: RobotId,
) -> Option<f64> {
    let traced = execution
        .robots
        .get(id.0)
        .is_some_and(|r| !r.nominal_states.is_empty());
    let tube = tubes.get(team.robot(id).class.0)?.as_ref()?;
    traced.then_some(tube.radius)
}

/// The trajectory robot `id` published at the last sampling instant at or
/// before output sample `k`, in the plane; empty when none was recorded.
fn predicted<M: Model>(
    team: &Team<M>,
    execution: &Execution,
    id: RobotId,
    k: usize,
) -> Vec<[f64; 2]> {
    let dim = team.class_of(id).position.len();
    let period = k / execution.samples_per_period.max(1);
    let Some(trace) = execution.robots.get(id.0) else {
        return Vec::new();
    };
    let Some(path) = trace
        .predicted
        .get(period.min(trace.predicted.len().saturating_sub(1)))
    else {
        return Vec::new();
    };
    if dim < 2 {
        return Vec::new();
    }
    path.chunks_exact(dim).map(|p| [p[0], p[1]]).collect()
}

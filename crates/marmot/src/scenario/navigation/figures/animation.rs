//! The report page's animation of the final execution (Section 7.4): `W`
//! and its RoI (7.1), each robot's ball of radius `𝔯_i` moving along its
//! executed trajectory, links to the robots within its sensing radius
//! `𝔡_i` (its neighbours `N_i`, (7.3)), and below them the executed run's
//! timed word (Def. 7.1) with the verdict of `φ_i` (and of `φ̄_i`).

use dynamics::Model;
use navigation::pipeline::Outcome;
use navigation::Team;

use crate::report::animation::{links_within, Animation, Frame, Region, Robot, Shape, Word};

/// The animation of `outcome`'s final execution; `None` unless the
/// workspace is planar.
pub(in crate::scenario::navigation) fn animation<M: Model>(
    team: &Team<M>,
    outcome: &Outcome,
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
    let robots = team
        .robot_ids()
        .map(|id| Robot::new(id.0, team.robot(id).name.clone(), team.class_of(id).radius))
        .collect();
    let execution = outcome.execution();
    let position = |id: navigation::RobotId, k: usize| {
        let state = execution.robots.get(id.0)?.states.get(k)?;
        let p = team.class_of(id).position_of(state);
        Some([p[0], p[1]])
    };
    let mut animation = Animation::sampled(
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
            Frame {
                t: execution.times[k],
                positions,
                links,
                ..Frame::default()
            }
        },
    );
    for task in &outcome.verification.tasks {
        let robot = team.robot(task.robot);
        animation.words.extend(Word::new(
            &robot.name,
            &task.run.word,
            &robot.formula,
            task.original.name(),
        ));
        if let Some((relaxed, verdict)) = &task.relaxed {
            let name = format!("{} (relaxed)", robot.name);
            animation
                .words
                .extend(Word::new(&name, &task.run.word, relaxed, verdict.name()));
        }
    }
    Some(animation)
}

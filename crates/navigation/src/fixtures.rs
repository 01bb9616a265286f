//! Small workspaces for the unit tests of Algorithm 2 and the execution:
//! the Nexus class of Section 7.4 in a row of RoI along `y = 0`.

use mitl::{Formula, Time};

use crate::ids::{ClassId, RoiId};
use crate::nexus;
use crate::robot::{Robot, Team};
use crate::route::Route;
use crate::workspace::{Roi, Workspace};

pub(crate) fn roi(name: &str, centre: [f64; 2], radius: f64, unsafe_region: bool) -> Roi {
    Roi {
        name: name.into(),
        centre: centre.to_vec(),
        radius,
        unsafe_region,
    }
}

/// `A = B((−1.2, 0), 0.5)`, `B = B((1.2, 0), 0.5)` and the given others.
pub(crate) fn row(others: Vec<Roi>) -> Workspace {
    let mut rois = vec![
        roi("A", [-1.2, 0.0], 0.5, false),
        roi("B", [1.2, 0.0], 0.5, false),
    ];
    rois.extend(others);
    Workspace::new(vec![-2.5, -2.5], vec![2.5, 2.5], rois).expect("valid")
}

/// Two Nexus robots at `(x, y, θ)` in `ws`.
pub(crate) fn pair(
    ws: Workspace,
    starts: [[f64; 3]; 2],
) -> Team<dynamics::models::Omnidirectional> {
    let robots = starts
        .iter()
        .enumerate()
        .map(|(i, s)| Robot {
            name: format!("{}", i + 1),
            class: ClassId(0),
            initial: s.to_vec(),
            sensing: nexus::SENSING,
            labels: vec![Default::default(); ws.rois().len()],
            formula: Formula::True,
        })
        .collect();
    Team::new(ws, vec![nexus::class()], robots).expect("valid team")
}

/// [`pair`] with world-frame inputs (`ẋ = u`, the model of
/// [`crate::Tube::integrator`]).
pub(crate) fn pair_world(
    ws: Workspace,
    starts: [[f64; 3]; 2],
) -> Team<dynamics::models::Omnidirectional> {
    let team = pair(ws, starts);
    let mut class = nexus::class();
    class.model = dynamics::models::Omnidirectional { body_frame: false };
    Team::new(
        team.workspace().clone(),
        vec![class],
        team.robots().to_vec(),
    )
    .expect("valid team")
}

/// `from` at 0, then `to` at `at` seconds, then waiting in `to` for ever.
pub(crate) fn go(from: usize, to: usize, at: u64) -> Route {
    Route {
        visits: vec![RoiId(from), RoiId(to)],
        times: vec![Time::ZERO, Time::from_integer(at)],
        cycle_start: 1,
        period: Time::from_integer(1000),
    }
}

//! The Section 7.4 experiment's set-up: three Nexus 10011 robots in
//! `W = [−2.5, 2.5]²` with five RoI, `R1`-`R4` missions and `R5` unsafe
//! (`obs`). The thesis gives the workspace, input box, radii, sensing,
//! horizon and weights, but not the RoI; the centres and radii here were
//! chosen so that Algorithm 2 ([`crate::transition`]) gives the thesis's
//! transition times (see `docs/navigation.md`, "Transitions").
//!
//! * Robots: [`Omnidirectional`] (state `x, y, θ`, body-frame velocity
//!   inputs), `|u_k| ≤ 0.15`, radius 0.4, sensing 2.
//! * DFHOCP: `T = 2 s`, `h = 0.1 s` (`N = 20`), 2 RK4 substeps,
//!   `Q = P = R = 0.5 I` with the rectangle rule on the integral of
//!   (7.8a): the stage weights passed are `h Q`, `h R`, the terminal `P`.
//! * The rest state is `θ = 0`; robots start at the centres of `R1`, `R2`,
//!   `R3` with `θ = 0`.

use std::collections::BTreeSet;

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Omnidirectional;
use mitl::Formula;
use nalgebra::DMatrix;

use crate::ids::ClassId;
use crate::robot::{Robot, RobotClass, Team};
use crate::workspace::{Roi, Workspace};

/// The sampling period `h` (seconds).
pub const H: f64 = 0.1;
/// The horizon `T` (seconds).
pub const T: f64 = 2.0;
/// The input bound `|u_k| ≤ 0.15`.
pub const U_MAX: f64 = 0.15;
/// The robots' radius `𝔯_i`.
pub const RADIUS: f64 = 0.4;
/// The robots' sensing radius `𝔡_i`.
pub const SENSING: f64 = 2.0;

/// The RoI `(name, centre, radius, unsafe)`.
pub const ROIS: [(&str, [f64; 2], f64, bool); 5] = [
    ("R1", [1.75, 0.4], 0.6, false),
    ("R2", [1.35, -1.6], 0.6, false),
    ("R3", [-1.55, -0.45], 0.6, false),
    ("R4", [-1.9, 1.25], 0.6, false),
    ("R5", [0.95, 1.45], 0.5, true),
];

/// The Nexus robot class.
pub fn class() -> RobotClass<Omnidirectional> {
    let steps = (T / H).round() as usize;
    RobotClass {
        name: "nexus".into(),
        model: Omnidirectional::default(),
        position: vec![0, 1],
        radius: RADIUS,
        rest: vec![0.0; 3],
        horizon: Horizon {
            steps,
            step: H,
            substeps: 2,
        },
        q: DMatrix::identity(3, 3) * (0.5 * H),
        r: DMatrix::identity(3, 3) * (0.5 * H),
        p: DMatrix::identity(3, 3) * 0.5,
        input_bounds: Bounds::symmetric(3, U_MAX),
        state_bounds: None,
        solver: SolverSettings::default(),
    }
}

/// The farthest a robot travels over one horizon: `T ‖(0.15, 0.15)‖`
/// (the body-frame box, rotated, bounds the planar speed by `0.15 √2`).
pub const REACH: f64 = T * U_MAX * std::f64::consts::SQRT_2;

/// The online solver: [`crate::execution::real_time_solver`].
pub fn online_solver() -> SolverSettings {
    crate::execution::real_time_solver()
}

/// The workspace with [`ROIS`].
pub fn workspace() -> Workspace {
    let rois = ROIS
        .iter()
        .map(|&(name, centre, radius, unsafe_region)| Roi {
            name: name.into(),
            centre: centre.to_vec(),
            radius,
            unsafe_region,
        })
        .collect();
    Workspace::new(vec![-2.5, -2.5], vec![2.5, 2.5], rois)
        .expect("the Section 7.4 workspace is valid")
}

/// The labels `L_i` of Section 7.4 for robot `i` (0-based): `obs` on `R5`,
/// `mission_{i,z}` on its two mission RoI.
pub fn labels(robot: usize) -> Vec<BTreeSet<String>> {
    let missions: [[usize; 2]; 3] = [[1, 3], [2, 4], [3, 2]];
    (1..=5)
        .map(|z| {
            let mut set = BTreeSet::new();
            if z == 5 {
                set.insert("obs".to_string());
            } else if missions[robot].contains(&z) {
                set.insert(format!("mission{}{}", robot + 1, z));
            }
            set
        })
        .collect()
}

/// The team: robots 1, 2, 3 at the centres of `R1`, `R2`, `R3`, with the
/// given tasks (in robot order).
///
/// Panics unless three formulas are given.
pub fn team(formulas: Vec<Formula>) -> Team<Omnidirectional> {
    assert_eq!(formulas.len(), 3, "the Section 7.4 team has three robots");
    let robots = formulas
        .into_iter()
        .enumerate()
        .map(|(i, formula)| {
            let c = ROIS[i].1;
            Robot {
                name: format!("{}", i + 1),
                class: ClassId(0),
                initial: vec![c[0], c[1], 0.0],
                sensing: SENSING,
                labels: labels(i),
                formula,
            }
        })
        .collect();
    Team::new(workspace(), vec![class()], robots).expect("the Section 7.4 team is valid")
}

//! Test fixtures: the team of Section 7.4 (three Nexus robots, four
//! mission RoI and the unsafe R5, the tasks φ_1-φ_3) on a hand-chosen
//! layout (the thesis's figure is missing), its transition tables, and
//! hand-built executions.

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Omnidirectional;
use mitl::Time;
use nalgebra::DMatrix;

use crate::ids::{ClassId, RoiId};
use crate::robot::{Robot, RobotClass, Team};
use crate::table::{Entry, Failure, TransitionTable};
use crate::trace::{Execution, Leg, RobotTrace};
use crate::workspace::{Roi, Workspace};

/// The RoI centres: R1-R4 at the corners, the unsafe R5 in the middle.
pub const CENTRES: [[f64; 2]; 5] = [
    [-1.6, 1.6],
    [1.6, 1.6],
    [-1.6, -1.6],
    [1.6, -1.6],
    [0.0, 0.0],
];

/// φ_1-φ_3 of Section 7.4 in mitl's syntax.
pub const TASKS: [&str; 3] = [
    "G[0,120] !obs && F[10,25] mission13 && F[30,45] mission11",
    "G[0,120] !obs && F[25,45] mission22 && F[50,80] mission24",
    "G[0,120] !obs && F[30,45] mission33 && F[60,75] mission32",
];

/// The team of Section 7.4 (`h = 1`, radius 0.4, sensing 2, |u_k| ≤ 0.15).
pub fn section_7_4() -> Team<Omnidirectional> {
    let rois = CENTRES
        .iter()
        .enumerate()
        .map(|(z, c)| Roi {
            name: format!("R{}", z + 1),
            centre: c.to_vec(),
            radius: 0.6,
            unsafe_region: z == 4,
        })
        .collect();
    let ws = Workspace::new(vec![-2.5, -2.5], vec![2.5, 2.5], rois).expect("workspace");
    let class = RobotClass {
        name: "nexus".into(),
        model: Omnidirectional { body_frame: false },
        position: vec![0, 1],
        radius: 0.4,
        rest: vec![0.0; 3],
        horizon: Horizon {
            steps: 2,
            step: 1.0,
            substeps: 1,
        },
        q: DMatrix::identity(3, 3) * 0.5,
        r: DMatrix::identity(3, 3) * 0.5,
        p: DMatrix::identity(3, 3) * 0.5,
        input_bounds: Bounds::symmetric(3, 0.15),
        state_bounds: None,
        solver: SolverSettings::default(),
    };
    let robots = (0..3)
        .map(|i| {
            let start = CENTRES[[0, 1, 2][i]];
            Robot {
                name: format!("robot{}", i + 1),
                class: ClassId(0),
                initial: vec![start[0], start[1], 0.0],
                sensing: 2.0,
                labels: crate::nexus::labels(i),
                formula: mitl::parse(TASKS[i]).expect("task"),
            }
        })
        .collect();
    Team::new(ws, vec![class], robots).expect("team")
}

/// A table with the given undirected pairs (1-based RoI numbers) and
/// durations in periods of `h = 1`; every other pair is blocked, pairs
/// into R5 are unsafe.
pub fn table(pairs: &[(usize, usize, u64)]) -> TransitionTable {
    let n = CENTRES.len();
    let mut entries = vec![vec![None; n]; n];
    for (s, row) in entries.iter_mut().enumerate() {
        for (d, e) in row.iter_mut().enumerate() {
            if s == d {
                continue;
            }
            *e = Some(if d == 4 {
                Entry::Unreachable(Failure::UnsafeTarget)
            } else {
                Entry::Unreachable(Failure::Blocked {
                    roi: RoiId(4),
                    period: 1,
                })
            });
        }
    }
    for &(a, b, periods) in pairs {
        entries[a - 1][b - 1] = Some(Entry::Reached { periods });
        entries[b - 1][a - 1] = Some(Entry::Reached { periods });
    }
    TransitionTable {
        class: ClassId(0),
        h: Time::from_integer(1),
        entries,
    }
}

/// The three durations Section 7.4 reports, as one class table.
pub fn thesis_table(_team: &Team<Omnidirectional>) -> TransitionTable {
    table(&[(1, 3, 18), (2, 4, 20), (2, 3, 16)])
}

/// The thesis's three durations completed with hand-chosen ones for the
/// other pairs of mission RoI (R1-R2 14, R1-R4 24, R3-R4 14).
pub fn full_table() -> TransitionTable {
    table(&[
        (1, 3, 18),
        (2, 4, 20),
        (2, 3, 16),
        (1, 2, 14),
        (1, 4, 24),
        (3, 4, 14),
    ])
}

/// An execution with `h = 1`, one output sample per period, of robots
/// following the given position sequences (one `[x, y]` per instant),
/// inputs zero, and the given legs.
pub fn execution(paths: &[Vec<[f64; 2]>], legs: Vec<Vec<Leg>>) -> Execution {
    let periods = paths[0].len() - 1;
    let robots = paths
        .iter()
        .zip(legs)
        .map(|(path, legs)| RobotTrace {
            states: path.iter().map(|p| vec![p[0], p[1], 0.0]).collect(),
            inputs: vec![vec![0.0; 3]; periods],
            solves: Vec::new(),
            legs,
            ..RobotTrace::default()
        })
        .collect();
    Execution {
        h: Time::from_integer(1),
        periods,
        samples_per_period: 1,
        times: (0..=periods).map(|k| k as f64).collect(),
        robots,
    }
}

/// A straight drive from RoI `a` to RoI `b` (0-based) starting at `start`
/// and taking `periods`, then a rest at `b`: positions at every instant of
/// `0..=total`.
pub fn drive(a: usize, b: usize, start: usize, periods: usize, total: usize) -> Vec<[f64; 2]> {
    let (p, q) = (CENTRES[a], CENTRES[b]);
    (0..=total)
        .map(|k| {
            let s = (k.saturating_sub(start) as f64 / periods as f64).min(1.0);
            [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])]
        })
        .collect()
}

/// A mock closed loop (`h = 1`, one sample per period): each robot follows
/// its route, driving each leg in a straight line for the table's duration
/// plus `delay(robot, from, to, start).0` periods (yielding to the robots
/// of `.1`), waiting at equal consecutive visits until the next visit's
/// planned time, up to `horizon` periods. The ball enters the target
/// exactly at the leg's last period.
pub fn simulate(
    table: &TransitionTable,
    routes: &[crate::Route],
    horizon: usize,
    delay: fn(crate::RobotId, RoiId, RoiId, usize) -> (usize, Vec<usize>),
) -> Execution {
    let mut paths = Vec::new();
    let mut all_legs = Vec::new();
    for (i, route) in routes.iter().enumerate() {
        let (mut at, _) = route.visit(0).expect("start");
        let mut now = 0usize;
        let mut path = vec![CENTRES[at.0]];
        let mut legs = Vec::new();
        let mut l = 1;
        while now < horizon {
            let (z, planned) = route.visit(l).expect("visit");
            l += 1;
            if z == at {
                let until = (planned.to_f64().round() as usize)
                    .max(now + 1)
                    .min(horizon);
                path.extend(std::iter::repeat_n(CENTRES[at.0], until - now));
                now = until;
                continue;
            }
            let (extra, yielded) = delay(crate::RobotId(i), at, z, now);
            let d = table.periods(at, z).expect("a transition") as usize + extra;
            let (p, q) = (CENTRES[at.0], CENTRES[z.0]);
            let length = ((q[0] - p[0]).powi(2) + (q[1] - p[1]).powi(2)).sqrt();
            let near = 1.0 - 0.25 / length;
            // The segment passes the origin closer than 1.0.
            let diagonal = (p[0] * q[1] - p[1] * q[0]).abs() / length < 1.0
                && p[0] * (p[0] - q[0]) + p[1] * (p[1] - q[1]) > 0.0;
            for j in 1..=d {
                let s = if j == d {
                    1.0
                } else {
                    near * j as f64 / (d - 1) as f64
                };
                let mut x = [p[0] + s * (q[0] - p[0]), p[1] + s * (q[1] - p[1])];
                if diagonal {
                    // Bend around the unsafe R5 at the origin.
                    let bend = 1.2 * (std::f64::consts::PI * s).sin();
                    x[0] += bend * (q[1] - p[1]) / length;
                    x[1] -= bend * (q[0] - p[0]) / length;
                }
                path.push(x);
            }
            legs.push(Leg {
                from: at,
                to: z,
                start: now,
                arrival: (now + d <= horizon).then_some(now + d),
                yielded_to: yielded.into_iter().map(crate::RobotId).collect(),
            });
            now += d;
            at = z;
        }
        path.truncate(horizon + 1);
        paths.push(path);
        all_legs.push(legs);
    }
    execution(&paths, all_legs)
}

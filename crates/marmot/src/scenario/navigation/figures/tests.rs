//! The helpers on small hand-made inputs, and the files of a hand-made
//! execution of a two-robot team.

use std::collections::BTreeSet;

use control::nmpc::{Bounds, Horizon, SolverSettings};
use dynamics::models::Omnidirectional;
use mitl::Time;
use nalgebra::DMatrix;
use navigation::{
    ClassId, Execution, Robot, RobotClass, RobotId, RobotTrace, Roi, Team, Workspace,
};

use super::timeline::{deadlines, hold_last_letter, windows, Deadline, Relaxed};
use super::traces::{clearance, trajectory_header};
use super::*;
use crate::report::figure::{Timeline, WindowKind};

const CENTRES: [[f64; 2]; 4] = [[-1.6, 1.6], [1.6, 1.6], [-1.6, -1.6], [1.6, -1.6]];

/// R1-R3 and the unsafe R4 (`obs`); `robot1` from R1 must reach R3
/// (`mission13`) in [10, 25], `robot2` stays in R2 (`home2`).
fn team() -> Team<Omnidirectional> {
    let rois = CENTRES
        .iter()
        .enumerate()
        .map(|(z, c)| Roi {
            name: format!("R{}", z + 1),
            centre: c.to_vec(),
            radius: 0.6,
            unsafe_region: z == 3,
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
        q: DMatrix::identity(3, 3),
        r: DMatrix::identity(3, 3),
        p: DMatrix::identity(3, 3),
        input_bounds: Bounds::symmetric(3, 0.2),
        state_bounds: None,
        solver: SolverSettings::default(),
    };
    let labels = |names: [&str; 4]| -> Vec<BTreeSet<String>> {
        names
            .iter()
            .map(|n| n.split_whitespace().map(String::from).collect())
            .collect()
    };
    let robot = |name: &str, start: [f64; 2], l, formula: &str| Robot {
        name: name.into(),
        class: ClassId(0),
        initial: vec![start[0], start[1], 0.0],
        sensing: 2.0,
        labels: l,
        formula: mitl::parse(formula).expect("formula"),
    };
    let robots = vec![
        robot(
            "robot1",
            CENTRES[0],
            labels(["", "", "mission13", "obs"]),
            "G[0,40] !obs && F[10,25] mission13",
        ),
        robot(
            "robot2",
            CENTRES[1],
            labels(["", "home2", "", "obs"]),
            "F[0,5] home2",
        ),
    ];
    Team::new(ws, vec![class], robots).expect("team")
}

/// `h = 1`, one sample per period, 20 periods: `robot1` drives from R1 to
/// R3 at `(0, −3.2/16)` over 16 periods, then rests; `robot2` rests.
fn execution() -> Execution {
    let v = -3.2 / 16.0;
    let y = |k: usize| CENTRES[0][1] + v * k.min(16) as f64;
    let mover = RobotTrace {
        states: (0..=20).map(|k| vec![CENTRES[0][0], y(k), 0.0]).collect(),
        inputs: (0..20)
            .map(|k| vec![0.0, if k < 16 { v } else { 0.0 }, 0.0])
            .collect(),
        ..RobotTrace::default()
    };
    let rest = RobotTrace {
        states: vec![vec![CENTRES[1][0], CENTRES[1][1], 0.0]; 21],
        inputs: vec![vec![0.0; 3]; 20],
        ..RobotTrace::default()
    };
    Execution {
        h: Time::from_integer(1),
        periods: 20,
        samples_per_period: 1,
        times: (0..=20).map(f64::from).collect(),
        robots: vec![mover, rest],
    }
}

/// `robot1`'s task relaxed by 5.
fn relaxed() -> Relaxed {
    Relaxed {
        formula: mitl::parse("G[0,45] !obs && F[10,30] mission13").expect("formula"),
        by: Time::from_integer(5),
    }
}

fn deadline(atom: &str, from: f64, to: f64) -> Deadline {
    Deadline {
        atom: atom.into(),
        from,
        to,
    }
}

#[test]
fn deadlines_are_the_top_level_eventually_windows() {
    let f =
        mitl::parse("G[0,120] !obs && F[10,25] mission13 && F[30,45] mission11").expect("formula");
    assert_eq!(
        deadlines(&f),
        [
            deadline("mission13", 10.0, 25.0),
            deadline("mission11", 30.0, 45.0)
        ]
    );
    let f = mitl::parse("F[2,inf) a || (b && F[0,5) c)").expect("formula");
    assert_eq!(
        deadlines(&f),
        [deadline("a", 2.0, f64::INFINITY), deadline("c", 0.0, 5.0)]
    );
    for relative in [
        "G F[0,5] a",
        "!F[0,5] a",
        "F[0,5] (a && b)",
        "a -> F[0,5] b",
    ] {
        let f = mitl::parse(relative).expect("formula");
        assert!(deadlines(&f).is_empty(), "{relative}");
    }
}

#[test]
fn windows_land_on_their_atoms_rows() {
    let f = mitl::parse("F[10,25] mission13 && F[1,2] elsewhere").expect("formula");
    let w = windows(&["mission11", "mission13", "obs"], &f, WindowKind::Relaxed);
    assert_eq!(w.len(), 1, "no row for `elsewhere`");
    assert_eq!((w[0].row, w[0].from, w[0].to), (1, 10.0, 25.0));
    assert_eq!(w[0].kind, WindowKind::Relaxed);
}

#[test]
fn the_last_letter_is_held_to_the_end_of_the_execution() {
    let mut t = Timeline {
        rows: vec![
            ("a".into(), vec![(0.0, 3.0), (5.0, 5.0)]),
            ("b".into(), vec![(3.0, 5.0)]),
        ],
        range: Some((0.0, 5.0)),
        ..Timeline::default()
    };
    hold_last_letter(&mut t, 5.0, 9.0);
    assert_eq!(t.rows[0].1, [(0.0, 3.0), (5.0, 9.0)]);
    assert_eq!(t.rows[1].1, [(3.0, 5.0)], "b ended with the last letter");
    assert_eq!(t.range, Some((0.0, 9.0)));
}

#[test]
fn trajectory_columns_and_clearances() {
    let (team, exec) = (team(), execution());
    assert_eq!(
        trajectory_header(&team),
        [
            "t",
            "robot1_x1",
            "robot1_x2",
            "robot1_u1",
            "robot1_u2",
            "robot1_u3",
            "robot2_x1",
            "robot2_x2",
            "robot2_u1",
            "robot2_u2",
            "robot2_u3",
        ]
    );
    // 3.2 apart at the start, radii 0.4 each.
    let gap = clearance(&team, &exec, RobotId(0), RobotId(1), 0);
    assert!((gap - 2.4).abs() < 1e-12, "{gap}");
    let csv = traces::trajectories(&team, &exec).contents;
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 21);
    assert_eq!(lines[1], "0,-1.6,1.6,0,-0.2,0,1.6,1.6,0,0,0");
    assert!(
        lines[21].ends_with(",NaN,NaN,NaN"),
        "no input after the last period"
    );
    let d = traces::distances(&team, &exec).expect("a pair");
    let mut d = d.contents.lines();
    assert_eq!(d.next(), Some("t,robot1-robot2,min"));
    assert_eq!(d.next(), Some("0,2.4000000000000004,2.4000000000000004"));
}

#[test]
fn input_steps_hold_each_period() {
    let u = vec![vec![1.0, 2.0], vec![3.0]];
    let s = inputs::steps(&u, 1, 0.5);
    assert_eq!(s[..2], [(0.0, 2.0), (0.5, 2.0)]);
    assert!(s[2].1.is_nan() && s[3].0 == 1.0);
}

#[test]
fn every_file_is_written_and_names_what_it_shows() {
    let (team, exec) = (team(), execution());
    let files = files_of(&team, &exec, &[Some(relaxed()), None]).expect("files");
    let names: Vec<String> = files.iter().map(|f| f.name.display().to_string()).collect();
    assert_eq!(
        names,
        [
            "workspace.svg",
            "workspace-robot1.svg",
            "workspace-robot2.svg",
            "inputs-robot1.svg",
            "inputs-robot2.svg",
            "timeline-robot1.svg",
            "timeline-robot2.svg",
            "trajectories.csv",
            "distances.csv",
        ]
    );
    let text = |name: &str| {
        let f = files.iter().find(|f| f.name.to_str() == Some(name));
        f.expect(name).contents.as_str()
    };
    for name in names.iter().filter(|n| n.ends_with(".svg")) {
        assert!(!text(name).contains("NaN"), "{name}");
    }
    let all = text("workspace.svg");
    for shown in [
        "R1",
        "R2",
        "R3",
        "R4",
        "robot1",
        "robot2",
        "mission13",
        "obs",
    ] {
        assert!(all.contains(shown), "workspace.svg lacks {shown}");
    }
    assert!(!text("workspace-robot1.svg").contains("robot2"));
    let inputs = text("inputs-robot1.svg");
    assert!(inputs.contains("u_3") && inputs.contains("upper bound"));
    let t1 = text("timeline-robot1.svg");
    assert!(t1.contains("mission13") && t1.contains("obs") && t1.contains("relaxed by 5"));
    assert!(!text("timeline-robot2.svg").contains("relaxed"));
}

#[test]
fn file_names_keep_only_safe_characters() {
    assert_eq!(file_part("robot 1/ü-x.y_z"), "robot_1_ü-x.y_z");
}

#[test]
fn the_files_of_a_pipeline_outcome() {
    use navigation::pipeline::{run, PipelineSettings};
    use navigation::{Entry, TransitionTable};
    // R1-R2-R3 pairwise in 16 periods; nothing enters the unsafe R4.
    let entries = (0..4)
        .map(|s| {
            (0..4)
                .map(|d| match (s, d) {
                    _ if s == d => None,
                    (_, 3) | (3, _) => Some(Entry::Unreachable(navigation::Failure::UnsafeTarget)),
                    _ => Some(Entry::Reached { periods: 16 }),
                })
                .collect()
        })
        .collect();
    let table = TransitionTable {
        class: ClassId(0),
        h: Time::from_integer(1),
        entries,
    };
    let team = team();
    let outcome = run(
        &team,
        vec![table],
        |_| Ok(execution()),
        &PipelineSettings::default(),
    )
    .expect("outcome");
    let files = files(&team, &outcome).expect("files");
    assert_eq!(files.len(), 9);
    assert!(files.iter().all(|f| !f.contents.is_empty()));
}

#[test]
fn a_robot_without_a_timed_run_gets_no_timeline() {
    let (team, mut exec) = (team(), execution());
    // robot2 recorded in no RoI at t = 0: Def. 7.1 gives it no run.
    exec.robots[1].states = vec![vec![0.0, 0.0, 0.0]; 21];
    let files = files_of(&team, &exec, &[None, None]).expect("files");
    let has = |name: &str| files.iter().any(|f| f.name.to_str() == Some(name));
    assert!(has("timeline-robot1.svg") && !has("timeline-robot2.svg"));
    assert!(has("workspace-robot2.svg") && has("distances.csv"));
}

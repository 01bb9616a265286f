//! The tube option of the executed run, end to end through `marmot run
//! --out DIR` on `scenarios/navigation-tube.toml` (a body-frame Nexus and
//! a world-frame robot under a bounded disturbance, one tube per class),
//! checked from the CSV files the run writes with this file's own
//! arithmetic: the real state within its tube radius of the nominal at
//! every output sample, no two real balls meeting, every task satisfied
//! for the monitor behind `marmot check`; the same run without the tubes
//! straying beyond the radii; and the refusals of tubes that cannot work.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{bad, marmot, navigation, scratch, stderr, stdout, write};
use serde_json::{json, Value};

const SCENARIO: &str = "scenarios/navigation-tube.toml";
/// The scenario's disturbance bound, robot radius and input bound.
const BOUND: f64 = 0.02;
const BALL: f64 = 0.4;
const INPUT: f64 = 0.15;
const H: f64 = 0.1;

/// The radii the scenario's tubes must guarantee, derived here: (4.14)
/// with `δ̃ = bound √3`; `J̲ = 1`, `L = 0` for `ẋ = u` (robot2, `k = 20`);
/// `J̲ = 1`, `L = max ‖(u_x, u_y)‖ = 0.15 √2` for `ẋ = R(θ) u` with the
/// rotated feedback (robot1, `k = 10`).
fn radii() -> [(&'static str, f64); 2] {
    let delta = BOUND * 3f64.sqrt();
    [
        ("robot1", delta / (10.0 - INPUT * 2f64.sqrt())),
        ("robot2", delta / 20.0),
    ]
}

fn text() -> String {
    std::fs::read_to_string(common::root().join(SCENARIO)).expect("the tube scenario")
}

/// The scenario with each `(from, to)` replaced once.
fn variant(dir: &Path, edits: &[(&str, &str)]) -> String {
    let mut text = text();
    for (from, to) in edits {
        assert!(text.contains(from), "{from} is not in the scenario");
        text = text.replacen(from, to, 1);
    }
    write(dir, "s.toml", &text)
}

/// The CSV's columns by header.
fn columns(path: &Path) -> BTreeMap<String, Vec<f64>> {
    navigation::columns(&std::fs::read_to_string(path).expect("csv"))
}

/// Runs `file` with `--out DIR/out`; the exit code, the JSON summary and
/// the output directory.
fn run(dir: &Path, file: &str) -> (Option<i32>, Value, std::path::PathBuf) {
    let out = dir.join("out");
    let o = marmot(&[
        "run",
        file,
        "--format",
        "json",
        "--out",
        &out.display().to_string(),
    ]);
    let summary = serde_json::from_str(&stdout(&o))
        .unwrap_or_else(|_| panic!("no JSON summary: {}", stderr(&o)));
    (o.status.code(), summary, out)
}

/// Asserts `‖x − x̄‖ ≤ radius` (all three state components of `tube.csv`)
/// at every output sample of `robot`; returns the largest.
fn within(tube: &BTreeMap<String, Vec<f64>>, robot: &str, radius: f64) -> f64 {
    let column = |what: &str, c: usize| &tube[&format!("{robot}_{what}{c}")];
    let mut worst: f64 = 0.0;
    for (k, time) in tube["t"].iter().enumerate() {
        let gap = (1..=3)
            .map(|c| (column("state", c)[k] - column("nominal", c)[k]).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            gap <= radius,
            "{robot}: ‖x − x̄‖ = {gap} > r = {radius} at t = {time}"
        );
        worst = worst.max(gap);
    }
    worst
}

/// The largest `‖x_a − x_b‖` over the samples of two position columns.
fn largest_gap(a: &BTreeMap<String, Vec<f64>>, b: &BTreeMap<String, Vec<f64>>, robot: &str) -> f64 {
    let (ax, ay) = (&a[&format!("{robot}_x1")], &a[&format!("{robot}_x2")]);
    let (bx, by) = (&b[&format!("{robot}_x1")], &b[&format!("{robot}_x2")]);
    assert_eq!(ax.len(), bx.len(), "the runs have different lengths");
    (0..ax.len())
        .map(|k| (ax[k] - bx[k]).hypot(ay[k] - by[k]))
        .fold(0.0, f64::max)
}

#[test]
fn the_tube_keeps_the_real_states_within_their_radii_and_the_run_safe() {
    let dir = scratch("nav-tube");
    let file = common::root().join(SCENARIO).display().to_string();
    let (code, summary, out) = run(&dir, &file);
    assert_eq!(code, Some(0), "{summary}");
    // (a) ‖x − x̄‖ ≤ r at every output sample, all three state components.
    let tube = columns(&out.join("tube.csv"));
    let samples = tube["t"].len();
    assert!(samples > 300, "{samples} samples");
    for (robot, radius) in radii() {
        let worst = within(&tube, robot, radius);
        // The disturbance acted, and the summary reports the same radius.
        assert!(worst > radius / 10.0, "{robot}: deviation {worst} only");
        let row = summary["tube"]
            .as_array()
            .expect("tube rows")
            .iter()
            .find(|r| r["robot"] == robot)
            .expect("the robot's tube");
        let said = row["radius"].as_f64().expect("radius");
        assert!((said - radius).abs() < 1e-12, "{robot}: {said} ≠ {radius}");
    }
    // (b) The real balls never meet, and stay inside W = [-2.5, 2.5] x [-2, 2].
    let traj = columns(&out.join("trajectories.csv"));
    let (p1, p2) = (
        (&traj["robot1_x1"], &traj["robot1_x2"]),
        (&traj["robot2_x1"], &traj["robot2_x2"]),
    );
    for (k, time) in traj["t"].iter().enumerate() {
        let d = (p1.0[k] - p2.0[k]).hypot(p1.1[k] - p2.1[k]);
        assert!(d > 2.0 * BALL, "the balls meet at t = {time}");
        for (x, y) in [(p1.0[k], p1.1[k]), (p2.0[k], p2.1[k])] {
            assert!(x.abs() + BALL <= 2.5 && y.abs() + BALL <= 2.0, "out of W");
        }
    }
    // (c) Each robot's timed run (Def. 7.1: an event when the whole real ball
    // enters a RoI, at the sampling instants), re-derived here, satisfies its
    // formula for `marmot check`.
    let rois = navigation::rois(&summary);
    let runs = summary["executed_runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    for run in runs {
        let robot = run["robot"].as_str().expect("robot");
        let letters = navigation::letters(run, &rois, &traj, BALL, 1.0 / H);
        assert!(letters.len() >= 2, "{robot} made no visit: {letters:?}");
        let word = write(
            &dir,
            &format!("{robot}.json"),
            &json!({ "prefix": letters }).to_string(),
        );
        let formula = run["formula"].as_str().expect("formula");
        let o = marmot(&["check", "--formula", formula, "--word", &word]);
        assert_eq!(o.status.code(), Some(0), "{robot}: {}", stdout(&o));
    }
    // The text summary names the tubes.
    let o = marmot(&["run", &file]);
    let text = stdout(&o);
    assert!(
        text.contains("tube: robot1 (class nexus, k = 10") && text.contains("class world, k = 20"),
        "{text}"
    );
}

#[test]
fn without_the_tubes_the_disturbed_run_strays_beyond_the_radii() {
    let no_tubes = [("tube = { gain = 10 }", ""), ("tube = { gain = 20 }", "")];
    let dir = scratch("nav-tube-open");
    let (code, summary, open) = run(&dir, &variant(&dir, &no_tubes));
    assert!(matches!(code, Some(0 | 1 | 3)), "{summary}");
    assert!(!open.join("tube.csv").exists(), "no nominal without a tube");
    assert!(summary["tube"].is_null());
    let calm = scratch("nav-tube-calm");
    let mut undisturbed = no_tubes.to_vec();
    undisturbed.push(("disturbance = { bound = 0.02, seed = 3 }", ""));
    let (code, summary, nominal) = run(&calm, &variant(&calm, &undisturbed));
    assert_eq!(code, Some(0), "{summary}");
    let (open, nominal) = (
        columns(&open.join("trajectories.csv")),
        columns(&nominal.join("trajectories.csv")),
    );
    for (robot, radius) in radii() {
        let strayed = largest_gap(&open, &nominal, robot);
        assert!(
            strayed > 2.0 * radius,
            "{robot}: without a tube the run strays only {strayed} ≤ 2 r = {}",
            2.0 * radius
        );
    }
}

/// Runs the variant and checks the refusal: exit 2, at `line`, saying `what`.
fn refused(name: &str, edits: &[(&str, &str)], line: &str, what: &str) {
    let dir = scratch(name);
    let file = variant(&dir, edits);
    let text = std::fs::read_to_string(&file).expect("variant");
    let at = text
        .find(line)
        .unwrap_or_else(|| panic!("{line} not in the variant"));
    let line = text[..at].matches('\n').count() + 1;
    let err = bad(&["run", &file]);
    assert!(err.contains(&format!("s.toml:{line}:")), "{name}: {err}");
    assert!(err.contains(what), "{name}: {err}");
}

#[test]
fn bad_tubes_are_refused_where_they_are_written() {
    // A non-positive gain, in a class and in [execution].
    refused(
        "tube-gain-zero",
        &[("tube = { gain = 10 }", "tube = { gain = 0 }")],
        "tube = { gain = 0 }",
        "class nexus: tube: gain = 0: a positive number",
    );
    refused(
        "tube-gain-negative",
        &[("tube = { gain = 20 }", "tube = { gain = -20 }")],
        "[execution]",
        "class world: tube: gain = -20",
    );
    // (4.13): the body-frame tube needs k > L = 0.15 √2.
    refused(
        "tube-gain-small",
        &[("tube = { gain = 10 }", "tube = { gain = 0.2 }")],
        "tube = { gain = 0.2 }",
        "(4.13)",
    );
    // A radius below what the gain guarantees under the disturbance.
    refused(
        "tube-radius-small",
        &[(
            "tube = { gain = 20 }",
            "tube = { gain = 8, radius = 0.001 }",
        )],
        "[execution]",
        "is below the bound",
    );
    // |κ| ≤ k r = 8 · 0.05 = 0.4 > 0.15: no input left for the nominal.
    refused(
        "tube-radius-input",
        &[("tube = { gain = 20 }", "tube = { gain = 8, radius = 0.05 }")],
        "[[classes]]\nname = \"world\"",
        "robot class world: its input box is empty once tightened by the tube (gain 8, radius 0.05)",
    );
    // k · dt = 60 · 0.02 > 1 (h = 0.1 s, 5 outputs per period, 1 RK4 step each).
    refused(
        "tube-gain-stiff",
        &[(
            "tube = { gain = 10 }",
            "tube = { gain = 60, radius = 0.001 }",
        )],
        "[[classes]]\nname = \"nexus\"",
        "robot class nexus: its tube gain 60 times the integration step 0.02 s exceeds 1",
    );
    // The tightened ball 0.4 + 0.12 does not fit in the start RoI A (0.5).
    refused(
        "tube-start-roi",
        &[("tube = { gain = 10 }", "tube = { gain = 1, radius = 0.12 }")],
        "[[robots]]\nname = \"robot1\"",
        "robot robot1: its ball tightened by the tube (radius 0.4 + tube 0.12) is not inside its start RoI A",
    );
}

#[test]
fn robots_that_start_closer_than_the_tightened_clearance_are_refused() {
    // One large RoI holding both robots 0.9 apart: 0.8 + margin 0.01 is
    // met, 0.81 + r1 + r2 = 0.91 is not.
    let edits = [
        (
            "[[rois]]\nname = \"A\"\ncentre = [-1.7, -0.55]\nradius = 0.5",
            "[[rois]]\nname = \"A\"\ncentre = [-1.2, -0.9]\nradius = 1.0",
        ),
        ("start = \"A\"", "position = [-1.65, -0.9]"),
        ("start = \"C\"", "position = [-0.75, -0.9]"),
        ("tube = { gain = 10 }", "tube = { gain = 1, radius = 0.05 }"),
        ("tube = { gain = 20 }", "tube = { gain = 1, radius = 0.05 }"),
    ];
    refused(
        "tube-start-pair",
        &edits,
        "[[robots]]\nname = \"robot1\"",
        "less than the clearance tightened by their tubes",
    );
}

#[test]
fn the_disturbed_section_7_4_run_keeps_its_tube_and_is_safe() {
    // Every real state is within r = 0.01 √3 / (20 − 0.15 √2) of its
    // nominal, the real balls (radius 0.4) never meet, and every check
    // passes: the tasks as Algorithm 3 left them (re-planned or relaxed,
    // each reported) hold on the executed runs.
    let file = common::root()
        .join("scenarios/navigation-tube-ch7-nexus.toml")
        .display()
        .to_string();
    let dir = scratch("nav-tube-ch7");
    let (code, summary, out) = run(&dir, &file);
    assert_eq!(code, Some(0), "{}", summary["verification"]);
    assert_eq!(summary["verification"]["failures"], json!([]));
    let traj = columns(&out.join("trajectories.csv"));
    let position = |r: &str, k: usize| (traj[&format!("{r}_x1")][k], traj[&format!("{r}_x2")][k]);
    for (k, time) in traj["t"].iter().enumerate() {
        for (a, b) in [
            ("robot1", "robot2"),
            ("robot1", "robot3"),
            ("robot2", "robot3"),
        ] {
            let ((xa, ya), (xb, yb)) = (position(a, k), position(b, k));
            let d = (xa - xb).hypot(ya - yb);
            assert!(d > 0.8, "{a} and {b} meet at t = {time}: {d}");
        }
    }
    let radius = 0.01 * 3f64.sqrt() / (20.0 - INPUT * 2f64.sqrt());
    let tube = columns(&out.join("tube.csv"));
    for robot in ["robot1", "robot2", "robot3"] {
        within(&tube, robot, radius);
    }
}

//! Property: on random workspaces and teams (`[random]`), every executed run
//! the tool calls satisfying is satisfying for the monitor behind
//! `marmot check`, with the timed run re-derived from `trajectories.csv`
//! (Def. 7.1: an event when the whole ball enters a RoI, at the sampling
//! instants), and no two robots ever meet.

mod common;

use common::navigation::{columns, letters, rois};
use common::{marmot, scratch, stderr, write};
use serde_json::{json, Value};

const H: f64 = 0.1;

fn scenario(seed: u64) -> String {
    format!(
        r#"kind = "navigation"
name = "random {seed}"
[workspace]
lower = [-3, -3]
upper = [3, 3]
[[classes]]
name = "fast"
model = {{ builtin = "omnidirectional" }}
position = [1, 2]
radius = 0.2
input = {{ bound = 0.5 }}
sampling = 0.1
horizon = 10
q = 1
r = 0.5
integral = true
[random]
seed = {seed}
robots = 3
rois = 5
roi_radius = [0.45, 0.6]
gap = 0.3
sensing = 1.5
visits = 2
horizon = 40
unsafe_rois = 1
"#
    )
}

#[test]
fn satisfying_executed_runs_are_satisfying_for_the_monitor() {
    let mut judged = 0;
    for seed in 1..=3 {
        let dir = scratch(&format!("nav-random-{seed}"));
        let file = write(&dir, "s.toml", &scenario(seed));
        let out = dir.join("out");
        let o = marmot(&[
            "run",
            &file,
            "--format",
            "json",
            "--out",
            &out.display().to_string(),
        ]);
        assert!(
            matches!(o.status.code(), Some(0 | 1 | 3)),
            "seed {seed}: {}",
            stderr(&o)
        );
        let s: Value = serde_json::from_str(&common::stdout(&o)).expect("json");
        let cols = columns(&std::fs::read_to_string(out.join("trajectories.csv")).expect("csv"));
        let rois = rois(&s);
        let t = &cols["t"];
        let names: Vec<String> = s["executed_runs"]
            .as_array()
            .expect("runs")
            .iter()
            .map(|r| r["robot"].as_str().expect("robot").to_string())
            .collect();
        for k in 0..t.len() {
            for (i, a) in names.iter().enumerate() {
                for b in &names[i + 1..] {
                    let d = ((cols[&format!("{a}_x1")][k] - cols[&format!("{b}_x1")][k]).powi(2)
                        + (cols[&format!("{a}_x2")][k] - cols[&format!("{b}_x2")][k]).powi(2))
                    .sqrt();
                    assert!(d > 0.4, "seed {seed}: {a} and {b} meet at t = {}", t[k]);
                }
            }
        }
        for run in s["executed_runs"].as_array().expect("runs") {
            if run["verdict"] != "satisfied" {
                continue;
            }
            let robot = run["robot"].as_str().expect("robot");
            let radius = run["radius"].as_f64().expect("radius");
            let letters = letters(run, &rois, &cols, radius, 1.0 / H);
            let word = write(
                &dir,
                &format!("{robot}.json"),
                &json!({ "prefix": letters }).to_string(),
            );
            let formula = run["formula"].as_str().expect("formula");
            let o = marmot(&["check", "--formula", formula, "--word", &word]);
            assert_eq!(
                o.status.code(),
                Some(0),
                "seed {seed}, {robot}: the tool says satisfied, the monitor says: {}",
                common::stdout(&o)
            );
            judged += 1;
        }
    }
    assert!(judged >= 3, "too few satisfied runs to judge ({judged})");
}

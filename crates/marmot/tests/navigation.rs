//! The Section 7.4 experiment end to end through `marmot run`, checked
//! independently of the code that produced it: distances and clearances
//! recomputed from `trajectories.csv`, the timed runs of Def. 7.1 derived
//! again from the sampled positions, and each robot's word judged by
//! `marmot check` (the monitor behind the command line, not the
//! navigation crate's checks).

mod common;

use std::collections::BTreeMap;

use common::csv::Table;
use common::{marmot, run_into, stderr, write};
use serde_json::{json, Value};

const RADIUS: f64 = 0.4;
const SCENARIO: &str = "scenarios/thesis/ch7-nexus.toml";

struct Disc {
    name: String,
    centre: [f64; 2],
    radius: f64,
    unsafe_region: bool,
}

fn discs(summary: &Value) -> Vec<Disc> {
    summary["workspace"]["rois"]
        .as_array()
        .expect("rois")
        .iter()
        .map(|r| Disc {
            name: r["name"].as_str().expect("name").into(),
            centre: [
                r["centre"][0].as_f64().expect("x"),
                r["centre"][1].as_f64().expect("y"),
            ],
            radius: r["radius"].as_f64().expect("radius"),
            unsafe_region: r["unsafe"].as_bool().expect("unsafe"),
        })
        .collect()
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Def. 7.1 again: at every sampling instant (every 0.1 s), the RoI that
/// holds the whole ball; an event when it changes to a RoI.
fn events(t: &[f64], x: &[f64], y: &[f64], rois: &[Disc]) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = Vec::new();
    let mut inside_before: Option<usize> = None;
    for k in 0..t.len() {
        let instant = (t[k] * 10.0).round();
        if (t[k] * 10.0 - instant).abs() > 1e-6 {
            continue;
        }
        let here = rois
            .iter()
            .position(|r| dist([x[k], y[k]], r.centre) + RADIUS < r.radius);
        if let Some(z) = here.filter(|_| here != inside_before) {
            out.push((rois[z].name.clone(), instant / 10.0));
        }
        inside_before = here;
    }
    out
}

#[test]
fn section_7_4_plans_executes_and_checks() {
    let (summary, out) = run_into("ch7", SCENARIO);
    assert_eq!(summary["status"], "passed", "{}", summary["verification"]);
    for row in summary["thesis_transition_times"]
        .as_array()
        .expect("thesis")
    {
        let d = row["difference"].as_f64().expect("computed");
        assert!(d.abs() <= 1.0, "{row}");
    }
    let cols = Table::read(&out.join("trajectories.csv")).columns();
    let rois = discs(&summary);
    let t = &cols["t"];
    let robots = ["robot1", "robot2", "robot3"];
    let pos = |r: &str| (&cols[&format!("{r}_x1")], &cols[&format!("{r}_x2")]);
    // No collision, no unsafe RoI met, inside W, at every output sample.
    for k in 0..t.len() {
        for (i, a) in robots.iter().enumerate() {
            let (ax, ay) = pos(a);
            let p = [ax[k], ay[k]];
            assert!(
                p.iter().all(|c| c.abs() <= 2.5 - RADIUS + 1e-9),
                "{a} leaves W at {}",
                t[k]
            );
            for r in rois.iter().filter(|r| r.unsafe_region) {
                assert!(
                    dist(p, r.centre) > RADIUS + r.radius,
                    "{a} meets {} at {}",
                    r.name,
                    t[k]
                );
            }
            for b in &robots[i + 1..] {
                let (bx, by) = pos(b);
                assert!(
                    dist(p, [bx[k], by[k]]) > 2.0 * RADIUS,
                    "{a} and {b} collide at {}",
                    t[k]
                );
            }
        }
    }
    // Inputs within |u_k| <= 0.15.
    for r in robots {
        for c in 1..=3 {
            let u = &cols[&format!("{r}_u{c}")];
            assert!(
                u.iter()
                    .filter(|v| v.is_finite())
                    .all(|v| v.abs() <= 0.15 + 1e-9),
                "{r} u{c}"
            );
        }
    }
    // The executed runs, derived again, and judged by `marmot check`.
    let scratch = common::scratch("ch7-words");
    for (i, r) in robots.iter().enumerate() {
        let (x, y) = pos(r);
        let ours = events(t, x, y, &rois);
        let reported: Vec<(String, f64)> = summary["executed_runs"][i]["events"]
            .as_array()
            .expect("events")
            .iter()
            .map(|e| {
                let time: f64 = e["time"]
                    .as_str()
                    .expect("time")
                    .parse()
                    .unwrap_or_else(|_| {
                        let (n, d) = e["time"]
                            .as_str()
                            .expect("time")
                            .split_once('/')
                            .expect("fraction");
                        n.parse::<f64>().expect("n") / d.parse::<f64>().expect("d")
                    });
                (e["roi"].as_str().expect("roi").to_string(), time)
            })
            .collect();
        assert_eq!(ours.len(), reported.len(), "{r}: {ours:?} vs {reported:?}");
        for (a, b) in ours.iter().zip(&reported) {
            assert!(
                a.0 == b.0 && (a.1 - b.1).abs() < 1e-9,
                "{r}: {a:?} vs {b:?}"
            );
        }
        let labels = robot_labels(i);
        let letters: Vec<Value> = ours
            .iter()
            .map(|(roi, time)| json!({ "props": labels.get(roi.as_str()).cloned().unwrap_or_default(), "time": format!("{}/10", (time * 10.0).round()) }))
            .collect();
        let word = write(
            &scratch,
            &format!("{r}.json"),
            &json!({ "prefix": letters }).to_string(),
        );
        let formula = summary["executed_runs"][i]["formula"]
            .as_str()
            .expect("formula");
        let o = marmot(&["check", "--formula", formula, "--word", &word]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{r}: {formula}: {}",
            common::stdout(&o)
        );
        assert!(stderr(&o).is_empty() || !stderr(&o).contains("panicked"));
    }
}

/// The labels of Section 7.4 (as in the scenario file).
fn robot_labels(robot: usize) -> BTreeMap<&'static str, Vec<String>> {
    let own: [&[(&str, &str)]; 3] = [
        &[("R1", "mission11"), ("R3", "mission13")],
        &[("R2", "mission22"), ("R4", "mission24")],
        &[("R3", "mission33"), ("R2", "mission32")],
    ];
    let mut labels: BTreeMap<&str, Vec<String>> = own[robot]
        .iter()
        .map(|(z, p)| (*z, vec![p.to_string()]))
        .collect();
    labels.insert("R5", vec!["obs".into()]);
    labels
}

#[test]
fn the_summary_reports_what_the_issue_asks() {
    let o = marmot(&["run", SCENARIO, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s: Value = serde_json::from_str(&common::stdout(&o)).expect("json");
    for key in [
        "transition_tables",
        "thesis_transition_times",
        "plans",
        "algorithm3",
        "executed_runs",
        "verification",
        "solver",
        "timing",
    ] {
        assert!(!s[key].is_null(), "summary lacks {key}");
    }
    assert!(
        s["verification"]["closest"]["clearance"]
            .as_f64()
            .expect("closest")
            > 0.0
    );
    assert!(
        s["verification"]["unsafe_clearance"][0]["clearance"]
            .as_f64()
            .expect("R5")
            > 0.0
    );
    assert_eq!(
        s["verification"]["inputs"]
            .as_array()
            .expect("inputs")
            .len(),
        9
    );
    assert!(s["solver"]["median_ms"].as_f64().expect("median") > 0.0);
}

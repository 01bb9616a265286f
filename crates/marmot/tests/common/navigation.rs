//! Reading a navigation run's `--out` files back with the tests' own
//! arithmetic: CSV columns, the RoI of `summary.json`, and a robot's timed
//! run (Def. 7.1) re-derived from its sampled positions.

use std::collections::BTreeMap;

use serde_json::{json, Value};

/// The columns of a CSV text, by header.
pub fn columns(text: &str) -> BTreeMap<String, Vec<f64>> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let mut cols: BTreeMap<String, Vec<f64>> =
        header.iter().map(|h| (h.to_string(), Vec::new())).collect();
    for line in lines {
        for (h, v) in header.iter().zip(line.split(',')) {
            cols.get_mut(*h)
                .expect("column")
                .push(v.parse().unwrap_or(f64::NAN));
        }
    }
    cols
}

/// The RoI of a summary: name, centre, radius.
pub fn rois(summary: &Value) -> Vec<(String, [f64; 2], f64)> {
    summary["workspace"]["rois"]
        .as_array()
        .expect("rois")
        .iter()
        .map(|r| {
            let c = [
                r["centre"][0].as_f64().expect("x"),
                r["centre"][1].as_f64().expect("y"),
            ];
            (
                r["name"].as_str().expect("name").into(),
                c,
                r["radius"].as_f64().expect("r"),
            )
        })
        .collect()
}

/// The letters of `run`'s robot (an entry of `executed_runs`), from the
/// columns of `trajectories.csv`: an event at every sampling instant (of
/// `periods_per_second` per second, a whole number; times written as
/// fractions of it) where the whole ball of `radius` is inside a RoI it
/// was not inside at the previous instant.
pub fn letters(
    run: &Value,
    rois: &[(String, [f64; 2], f64)],
    cols: &BTreeMap<String, Vec<f64>>,
    radius: f64,
    periods_per_second: f64,
) -> Vec<Value> {
    let robot = run["robot"].as_str().expect("robot");
    let (x, y) = (&cols[&format!("{robot}_x1")], &cols[&format!("{robot}_x2")]);
    let t = &cols["t"];
    let mut letters = Vec::new();
    let mut before: Option<usize> = None;
    for k in 0..t.len() {
        let instant = (t[k] * periods_per_second).round();
        if (t[k] * periods_per_second - instant).abs() > 1e-6 {
            continue;
        }
        let here = rois
            .iter()
            .position(|(_, c, p)| (x[k] - c[0]).hypot(y[k] - c[1]) + radius < *p);
        if let Some(z) = here.filter(|_| here != before) {
            let props = run["labels"][&rois[z].0].clone();
            let time = format!("{instant}/{periods_per_second}");
            letters.push(json!({ "props": props, "time": time }));
        }
        before = here;
    }
    letters
}

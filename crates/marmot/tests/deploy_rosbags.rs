//! The payloads of a deployed run decoded by an independent ROS 2 message
//! library: `marmot deploy --record` writes every payload each agent puts,
//! raw; the `rosbags` package from PyPI (in a virtual environment this test
//! makes, see `common::python`) deserialises them as
//! `nav_msgs/msg/Path` and `geometry_msgs/msg/PoseStamped` (ROS 2 Humble's
//! definitions); stamps, frame, poses and counts are checked against the
//! run's CSV traces and summary.
//!
//! Without `python3 -m venv` or the package, the test is skipped with a
//! message; under `CI=true` it fails instead.

mod common;

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use common::csv::Table;
use common::python::{bounded, venv};
use common::{marmot, root, scratch, stderr};
use serde_json::Value;

/// Decodes every recorded payload under the directory named on the command
/// line, printing JSON: per robot, per topic, per period file.
const DECODER: &str = r#"
import json, pathlib, sys
from rosbags.typesys import Stores, get_typestore
store = get_typestore(Stores.ROS2_HUMBLE)
def pose(p):
    s, q = p.pose.position, p.pose.orientation
    return {"stamp": [p.header.stamp.sec, p.header.stamp.nanosec], "frame": p.header.frame_id,
            "position": [s.x, s.y, s.z], "orientation": [q.x, q.y, q.z, q.w]}
out = {}
for robot in sorted(pathlib.Path(sys.argv[1]).iterdir()):
    paths, states = {}, {}
    for f in sorted((robot / "prediction").glob("*.cdr")):
        m = store.deserialize_cdr(f.read_bytes(), "nav_msgs/msg/Path")
        paths[f.stem] = {"stamp": [m.header.stamp.sec, m.header.stamp.nanosec],
                         "frame": m.header.frame_id, "poses": [pose(p) for p in m.poses]}
    for f in sorted((robot / "state").glob("*.cdr")):
        states[f.stem] = pose(store.deserialize_cdr(f.read_bytes(), "geometry_msgs/msg/PoseStamped"))
    out[robot.name] = {"prediction": paths, "state": states}
print(json.dumps(out))
"#;

const PERIODS: usize = 20;
const H: f64 = 0.1;

fn seconds(stamp: &Value) -> f64 {
    stamp[0].as_f64().expect("sec") + stamp[1].as_f64().expect("nanosec") * 1e-9
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

/// A CSV trace as rows of numbers (header dropped).
fn read_csv(path: &Path) -> Vec<Vec<f64>> {
    Table::read(path).rows
}

#[test]
fn recorded_payloads_decode_with_rosbags_as_the_traces_say() {
    let Some(python) = venv("rosbags-venv", &["rosbags"]) else {
        return;
    };
    let dir = scratch("deploy-rosbags");
    // Section 4.4 shortened to 2 s (20 periods).
    let text = std::fs::read_to_string(root().join("scenarios/thesis/ch4-tube-nmpc.toml"))
        .expect("scenario");
    let short = text.replace("duration = 10.0", "duration = 2.0");
    assert_ne!(short, text, "the scenario's duration line moved");
    let scenario = dir.join("ch4-short.toml");
    std::fs::write(&scenario, short).expect("write scenario");
    let (out_dir, record) = (dir.join("out"), dir.join("record"));
    let out = marmot(&[
        "deploy",
        scenario.to_str().expect("utf-8"),
        "--out",
        out_dir.to_str().expect("utf-8"),
        "--record",
        record.to_str().expect("utf-8"),
        "--timeout-s",
        "200",
        "--deadline-ms",
        "20000",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let o = bounded(
        Command::new(&python).args(["-c", DECODER]).arg(&record),
        Duration::from_secs(120),
    )
    .expect("the decoder starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let decoded: Value = serde_json::from_slice(&o.stdout).expect("decoder JSON");
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out_dir.join("summary.json")).expect("summary"),
    )
    .expect("summary JSON");
    let agents = summary["deployment"]["agents"].as_array().expect("agents");
    for (label, agent) in ["1", "2", "3"].iter().zip(agents) {
        let robot = &decoded[format!("robot-{label}")];
        let (paths, states) = (
            robot["prediction"].as_object().expect("paths"),
            robot["state"].as_object().expect("states"),
        );
        assert_eq!(
            (paths.len(), states.len()),
            (PERIODS, PERIODS),
            "robot {label}"
        );
        assert_eq!(agent["messages_sent"], 2 * PERIODS, "{agent}");
        let trace = read_csv(&out_dir.join(format!("traces/agent-{label}.csv")));
        for k in 0..PERIODS {
            let name = format!("{k:06}");
            let (path, state) = (&paths[&name], &states[&name]);
            assert!(
                (seconds(&path["stamp"]) - k as f64 * H).abs() < 1e-9,
                "{path}"
            );
            assert_eq!(path["frame"], "world");
            let poses = path["poses"].as_array().expect("poses");
            assert_eq!(poses.len(), 11, "N + 1 poses");
            for (s, p) in poses.iter().enumerate() {
                assert!(
                    (seconds(&p["stamp"]) - (k + s) as f64 * H).abs() < 1e-9,
                    "{p}"
                );
                assert_eq!(numbers(&p["orientation"]), [0.0, 0.0, 0.0, 1.0]);
                assert_eq!(numbers(&p["position"])[2], 0.0);
            }
            // The first pose is the nominal position x̄(t_k): trace row 10 k,
            // columns xbar1, xbar2; the state message is that pose.
            let first = numbers(&poses[0]["position"]);
            let row = &trace[10 * k];
            assert!((row[0] - k as f64 * H).abs() < 1e-9);
            assert_eq!(&first[..2], &row[3..5], "robot {label} period {k}");
            assert_eq!(state["position"], poses[0]["position"]);
            assert_eq!(state["stamp"], path["stamp"]);
            // The next pose is the one-step prediction of the nominal state,
            // which the integration reaches up to the DFHOCP's discretisation.
            if k + 1 < PERIODS {
                let next = numbers(&poses[1]["position"]);
                let reached = &trace[10 * (k + 1)];
                let gap = ((next[0] - reached[3]).powi(2) + (next[1] - reached[4]).powi(2)).sqrt();
                assert!(gap < 1e-2, "robot {label} period {k}: {gap}");
            }
        }
    }
}

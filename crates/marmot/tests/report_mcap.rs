//! `run.mcap` read back by an independent reader: the `mcap` package from
//! PyPI with `mcap-protobuf-support`, in a virtual environment this test
//! creates ([`common::python::venv`]). Its channels, schema names, message counts and log times are
//! checked against the CSV traces of the same run, and the decoded poses
//! and plot messages against the CSV values; tube-nmpc's tube entities in
//! `/scene/robots` against summary.json's tube radius and the CSV's nominal
//! states.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Duration;

use common::command_into;
use common::python::{bounded, venv};
use serde_json::Value;

/// The longest the reader may take on the files.
const READ: Duration = Duration::from_secs(120);

/// Summarises each MCAP file named on the command line as JSON: per topic,
/// its schema, encodings, message count, first and last log time, and the
/// decoded messages' numbers (poses as `[x, y]`, JSON messages as objects,
/// scene updates as their log time and entities by id, each with its discs
/// `[x, y, size x, size y]`, spheres `[x, y, size]` and outlines' points).
const READER: &str = r#"
import json, sys
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

out = {}
for path in sys.argv[1:]:
    factory = DecoderFactory()  # it caches message classes by schema id, per file
    topics = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        decoders = {}
        for schema, channel, message in reader.iter_messages(log_time_order=True):
            t = topics.setdefault(channel.topic, {
                "schema": schema.name if schema else None,
                "schema_encoding": schema.encoding if schema else None,
                "encoding": channel.message_encoding,
                "count": 0, "first": message.log_time, "last": message.log_time,
                "values": [],
            })
            t["count"] += 1
            t["last"] = message.log_time
            if channel.message_encoding == "json":
                t["values"].append(json.loads(message.data))
                continue
            if channel.id not in decoders:
                decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
            m = decoders[channel.id](message.data)
            if schema.name == "foxglove.PoseInFrame":
                t["values"].append([m.pose.position.x, m.pose.position.y])
            elif schema.name == "foxglove.FrameTransforms":
                t["values"].append(len(m.transforms))
            elif schema.name == "foxglove.SceneUpdate":
                t["values"].append({"t": message.log_time, "entities": {e.id: {
                    "discs": [[c.pose.position.x, c.pose.position.y, c.size.x, c.size.y] for c in e.cylinders],
                    "spheres": [[c.pose.position.x, c.pose.position.y, c.size.x] for c in e.spheres],
                    "outlines": [[[p.x, p.y] for p in l.points] for l in e.lines],
                } for e in m.entities}})
            elif schema.name == "foxglove.PosesInFrame":
                first = m.poses[0].position if m.poses else None
                t["values"].append([len(m.poses), first and first.x, first and first.y, message.log_time])
        stats = reader.get_summary().statistics
        out[path] = {"topics": topics, "message_count": stats.message_count}
print(json.dumps(out))
"#;

#[test]
fn run_mcap_reads_back_with_the_mcap_package_as_the_csv_traces_say() {
    let Some(python) = venv("mcap-venv", &["mcap", "mcap-protobuf-support"]) else {
        return;
    };
    const CH4: &str = "scenarios/thesis/ch4-tube-nmpc.toml";
    // `marmot deploy` writes the same file from its agents' parts; a
    // deadline no fault-free period reaches, as in tests/deploy.rs.
    let deploy: &[&str] = &[
        "deploy",
        CH4,
        "--deadline-ms",
        "20000",
        "--timeout-s",
        "300",
    ];
    let runs: [(&str, &[&str], &str); 5] = [
        (
            "mcap-ch7",
            &["run", "scenarios/thesis/ch7-nexus.toml"],
            "trajectories.csv",
        ),
        ("mcap-ch4", &["run", CH4], ""),
        ("mcap-ch4-deploy", deploy, ""),
        (
            "mcap-ch3",
            &["run", "scenarios/thesis/ch3-formation.toml"],
            "",
        ),
        (
            "mcap-ch6",
            &["run", "scenarios/thesis/ch6-five-agents.toml"],
            "",
        ),
    ];
    let dirs: Vec<PathBuf> = runs
        .iter()
        .map(|(name, args, _)| command_into(name, args).1)
        .collect();
    let files: Vec<String> = dirs
        .iter()
        .map(|d| d.join("run.mcap").display().to_string())
        .collect();
    let mut args = vec!["-c".to_string(), READER.to_string()];
    args.extend(files.iter().cloned());
    let o = bounded(Command::new(&python).args(&args), READ).expect("the reader starts");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read: Value = serde_json::from_slice(&o.stdout).expect("the reader prints JSON");
    for ((dir, file), (_, args, trajectories)) in dirs.iter().zip(&files).zip(&runs) {
        let scenario = args[1];
        let summary = &read[file.as_str()];
        let topics = summary["topics"].as_object().expect("topics");
        let total: u64 = topics
            .values()
            .map(|t| t["count"].as_u64().unwrap_or(0))
            .sum();
        assert_eq!(summary["message_count"].as_u64(), Some(total), "{scenario}");
        check_frames(scenario, topics);
        let traces = csv_traces(dir);
        assert!(!traces.is_empty(), "{scenario}: no CSV trace");
        for (name, csv) in &traces {
            let topic = topics.get(&format!("/{name}"));
            let series = csv.rows.windows(2).all(|w| w[0][0] < w[1][0]);
            match topic {
                Some(topic) if series => check_trace(scenario, name, csv, topic),
                None if !series => {}
                _ => panic!("{scenario}: /{name} is logged iff its `t` increases ({series})"),
            }
        }
        let series = traces
            .values()
            .filter(|c| c.rows.windows(2).all(|w| w[0][0] < w[1][0]));
        assert!(series.count() > 0, "{scenario}: no time series");
        if !trajectories.is_empty() {
            // Navigation records what each robot predicted at every sampling
            // instant: every sample carries the DFHOCP's N + 1 = 21 positions.
            let predicted = &topics["/robot1/predicted"];
            assert_eq!(predicted["schema"], "foxglove.PosesInFrame");
            assert_eq!(predicted["count"], topics["/tf"]["count"], "{scenario}");
            let sizes = predicted["values"].as_array().expect("poses");
            assert!(sizes.iter().all(|n| n[0] == 21), "{scenario}");
            check_poses(
                scenario,
                &traces[trajectories.trim_end_matches(".csv")],
                topics,
            );
        }
        check_regions(scenario, &read_summary(dir), topics);
        if scenario.contains("tube-nmpc") {
            check_tube_nmpc(dir, &traces, topics);
        }
    }
}

fn read_summary(dir: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).expect("summary.json"))
        .expect("summary JSON")
}

/// `/scene/regions`: one message at the first sample, an entity per region
/// of the run as `summary.json` describes it: Section 7.4's workspace as an
/// outline of its corners and each RoI as a disc of its centre and
/// diameter; Chapter 4's state set `W`; Chapter 6's region of interest and
/// its labelled regions; none for the formation (bodies in space).
fn check_regions(scenario: &str, summary: &Value, topics: &serde_json::Map<String, Value>) {
    let t = &topics["/scene/regions"];
    assert_eq!(t["schema"], "foxglove.SceneUpdate", "{scenario}");
    assert_eq!(t["count"], 1, "{scenario}: once");
    assert_eq!(
        t["first"], topics["/tf"]["first"],
        "{scenario}: at the first sample"
    );
    let entities = t["values"][0]["entities"].as_object().expect("entities");
    let corners = |b: &Value| {
        let (lo, hi) = (&b["lower"], &b["upper"]);
        serde_json::json!([
            [lo[0], lo[1]],
            [hi[0], lo[1]],
            [hi[0], hi[1]],
            [lo[0], hi[1]]
        ])
    };
    let kind = summary["kind"].as_str().expect("kind");
    match kind {
        "navigation" => {
            let ws = &summary["workspace"];
            let rois = ws["rois"].as_array().expect("rois");
            assert_eq!(entities.len(), 1 + rois.len(), "{scenario}: W and the RoIs");
            assert_eq!(
                entities["region/0"]["outlines"][0],
                corners(ws),
                "{scenario}: W"
            );
            for roi in rois {
                let name = roi["name"].as_str().expect("name");
                let disc = &entities[&format!("region/{name}")]["discs"][0];
                let c = &roi["centre"];
                let d = 2.0 * roi["radius"].as_f64().expect("radius");
                assert_eq!(
                    disc,
                    &serde_json::json!([c[0], c[1], d, d]),
                    "{scenario}: {name}"
                );
            }
        }
        "tube-nmpc" => {
            assert_eq!(entities.len(), 1, "{scenario}: W");
            let w = &entities["region/W"]["outlines"][0];
            assert_eq!(
                w,
                &corners(&summary["tube_design"]["state_set"]),
                "{scenario}: W"
            );
        }
        "coupled-abstraction" => {
            let regions = summary["cells"]["regions"].as_u64().expect("regions") as usize;
            assert_eq!(
                entities.len(),
                1 + regions,
                "{scenario}: the RoI and its regions"
            );
            for (id, e) in entities {
                assert_eq!(
                    e["outlines"][0].as_array().map(Vec::len),
                    Some(4),
                    "{scenario}: {id}"
                );
            }
        }
        _ => assert!(entities.is_empty(), "{scenario}: {kind} has no regions"),
    }
}

/// tube-nmpc: per agent, its tube entity in every scene update
/// ([`check_tube_entities`]), the nominal trajectory it predicted at each
/// period (`N + 1` positions, the first its nominal state `x̄(t_k)` as its
/// CSV trace gives it at `t_k`), and the error columns `e = x − x̄` of its
/// plot topic.
fn check_tube_nmpc(
    dir: &Path,
    traces: &BTreeMap<String, Csv>,
    topics: &serde_json::Map<String, Value>,
) {
    let summary = read_summary(dir);
    let sim = &summary["simulation"];
    let periods = sim["periods"].as_u64().expect("periods");
    let steps = sim["horizon_steps"].as_u64().expect("horizon steps");
    let h = sim["sampling"].as_f64().expect("sampling");
    let agents = summary["agents"].as_array().expect("agents");
    for agent in agents {
        let label = agent["label"].as_str().expect("label");
        let what = format!("tube-nmpc agent {label}");
        let predicted = &topics[&format!("/agent_{label}/predicted")];
        assert_eq!(predicted["schema"], "foxglove.PosesInFrame", "{what}");
        assert_eq!(
            predicted["count"].as_u64(),
            Some(periods),
            "{what}: one per period"
        );
        let csv = &traces[&format!("traces/agent-{label}")];
        let column = |c: &str| csv.header.iter().position(|h| h == c).expect(c);
        let (xb1, xb2) = (column("xbar1"), column("xbar2"));
        for (k, m) in predicted["values"]
            .as_array()
            .expect("values")
            .iter()
            .enumerate()
        {
            let t_k = k as f64 * h;
            assert_eq!(m[0].as_u64(), Some(steps + 1), "{what}: N + 1 positions");
            assert_eq!(
                m[3].as_f64(),
                Some((t_k * 1e9).round()),
                "{what}: logged at t_k"
            );
            let row = csv
                .rows
                .iter()
                .find(|r| (r[0] - t_k).abs() < 1e-9)
                .unwrap_or_else(|| panic!("{what}: no sample at t = {t_k}"));
            let first = (m[1].as_f64().expect("x"), m[2].as_f64().expect("y"));
            assert!(
                (first.0 - row[xb1]).abs() < 1e-9 && (first.1 - row[xb2]).abs() < 1e-9,
                "{what}, period {k}: starts at {first:?}, nominal state ({}, {})",
                row[xb1],
                row[xb2]
            );
        }
        check_tube_entities(&what, agent, csv, &topics["/scene/robots"]);
        let plot = topics[&format!("/traces/agent-{label}")]["values"]
            .as_array()
            .expect("plot messages");
        let n = csv.header.iter().filter(|c| c.starts_with("xbar")).count();
        assert!(n >= 2, "{what}: {n} state components");
        for m in plot {
            for c in 1..=n {
                let get = |k: String| m[&k].as_f64().unwrap_or_else(|| panic!("{what}: {k}"));
                let e = get(format!("e{c}"));
                let x_minus_xbar = get(format!("x{c}")) - get(format!("xbar{c}"));
                assert!(
                    (e - x_minus_xbar).abs() <= 1e-12 * x_minus_xbar.abs().max(1.0),
                    "{what}: e{c}"
                );
            }
        }
    }
}

/// tube-nmpc: in every `/scene/robots` message, the agent's entity holds
/// one disc, its tube: of diameter twice the tube radius of summary.json,
/// centred at the nominal state `x̄` the CSV trace gives at that log time (4.11).
fn check_tube_entities(what: &str, agent: &Value, csv: &Csv, scene: &Value) {
    let label = agent["label"].as_str().expect("label");
    let radius = agent["tube_radius"].as_f64().expect("tube radius");
    let column = |c: &str| csv.header.iter().position(|h| h == c).expect(c);
    let (xb1, xb2) = (column("xbar1"), column("xbar2"));
    let messages = scene["values"].as_array().expect("scene updates");
    assert_eq!(
        messages.len(),
        csv.rows.len(),
        "{what}: one update per sample"
    );
    for (m, row) in messages.iter().zip(&csv.rows) {
        let ns = m["t"].as_f64().expect("log time");
        assert!(
            (ns - (row[0] * 1e9).round()).abs() <= 1.0,
            "{what}: at {ns} ns"
        );
        let entity = &m["entities"][&format!("robot/agent_{label}")];
        let discs = entity["discs"].as_array().expect("the robot's entity");
        assert_eq!(discs.len(), 1, "{what}, t = {}: one tube", row[0]);
        let d = &discs[0];
        let at = |i: usize| d[i].as_f64().expect("a number");
        assert_eq!(
            (at(2), at(3)),
            (2.0 * radius, 2.0 * radius),
            "{what}: the tube's diameter"
        );
        assert!(
            (at(0) - row[xb1]).abs() < 1e-9 && (at(1) - row[xb2]).abs() < 1e-9,
            "{what}, t = {}: tube at ({}, {}), nominal state ({}, {})",
            row[0],
            at(0),
            at(1),
            row[xb1],
            row[xb2]
        );
    }
}

/// The per-sample topics: the published Foxglove schemas, protobuf, one
/// message per sample on each, at the same log times.
fn check_frames(scenario: &str, topics: &serde_json::Map<String, Value>) {
    let tf = &topics["/tf"];
    assert_eq!(tf["schema"], "foxglove.FrameTransforms", "{scenario}");
    assert_eq!(tf["schema_encoding"], "protobuf", "{scenario}");
    assert_eq!(tf["encoding"], "protobuf", "{scenario}");
    let robots = tf["values"][0].as_u64().expect("transforms");
    assert!(robots >= 2, "{scenario}: {robots} robots");
    let poses: Vec<&Value> = topics
        .iter()
        .filter(|(name, _)| name.ends_with("/pose"))
        .map(|(_, t)| t)
        .collect();
    assert_eq!(
        poses.len() as u64,
        robots,
        "{scenario}: one pose topic per robot"
    );
    for t in poses.iter().copied().chain([&topics["/scene/robots"]]) {
        for key in ["count", "first", "last"] {
            assert_eq!(t[key], tf[key], "{scenario}: {key}");
        }
    }
    assert_eq!(poses[0]["schema"], "foxglove.PoseInFrame");
    let scene = &topics["/scene/robots"];
    assert_eq!(scene["schema"], "foxglove.SceneUpdate");
    let ids: Vec<&String> = scene["values"][0]["entities"]
        .as_object()
        .expect("entities")
        .keys()
        .collect();
    assert_eq!(
        ids.len() as u64,
        robots + 1,
        "{scenario}: robots and links: {ids:?}"
    );
    assert!(tf["first"].as_u64() < tf["last"].as_u64(), "{scenario}");
}

/// A CSV trace's plot topic: JSON with a JSON Schema, one message per row at
/// log time `t`, every column a field with the row's value.
fn check_trace(scenario: &str, name: &str, csv: &Csv, topic: &Value) {
    let what = format!("{scenario}: /{name}");
    assert_eq!(topic["encoding"], "json", "{what}");
    assert_eq!(topic["schema_encoding"], "jsonschema", "{what}");
    assert_eq!(
        topic["schema"],
        format!("marmot.{}", name.replace('/', ".")),
        "{what}"
    );
    assert_eq!(
        topic["count"].as_u64(),
        Some(csv.rows.len() as u64),
        "{what}"
    );
    let ns = |row: &[f64]| (row[0] * 1e9).round();
    let first = topic["first"].as_f64().expect("first");
    let last = topic["last"].as_f64().expect("last");
    assert!(
        (first - ns(&csv.rows[0])).abs() <= 1.0,
        "{what}: first {first}"
    );
    let end = ns(csv.rows.last().expect("rows"));
    assert!((last - end).abs() <= 1.0, "{what}: last {last}");
    let values = topic["values"].as_array().expect("values");
    for (row, message) in csv.rows.iter().zip(values) {
        for (column, &value) in csv.header.iter().zip(row) {
            let logged = &message[column];
            if value.is_finite() {
                assert_eq!(logged.as_f64(), Some(value), "{what}: {column}");
            } else {
                assert!(logged.is_null(), "{what}: {column} = {logged}");
            }
        }
    }
}

/// Each robot's logged pose is its position in `trajectories.csv`.
fn check_poses(scenario: &str, csv: &Csv, topics: &serde_json::Map<String, Value>) {
    let robots: Vec<&str> = csv
        .header
        .iter()
        .filter_map(|c| c.strip_suffix("_x1"))
        .collect();
    assert!(!robots.is_empty(), "{scenario}");
    for robot in robots {
        let column = |c: String| csv.header.iter().position(|h| *h == c).expect("column");
        let (x, y) = (column(format!("{robot}_x1")), column(format!("{robot}_x2")));
        let logged = topics[&format!("/{robot}/pose")]["values"]
            .as_array()
            .expect("poses");
        assert_eq!(logged.len(), csv.rows.len(), "{scenario}: {robot}");
        for (row, pose) in csv.rows.iter().zip(logged) {
            assert_eq!(pose[0].as_f64(), Some(row[x]), "{scenario}: {robot} x");
            assert_eq!(pose[1].as_f64(), Some(row[y]), "{scenario}: {robot} y");
        }
    }
}

/// A CSV trace, parsed here on its own (split at commas, `f64` cells).
struct Csv {
    header: Vec<String>,
    rows: Vec<Vec<f64>>,
}

/// Every `*.csv` under `dir` whose first column is `t`, by path without
/// `.csv` (a time series when `t` increases strictly).
fn csv_traces(dir: &Path) -> BTreeMap<String, Csv> {
    let mut out = BTreeMap::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(d) = pending.pop() {
        for entry in std::fs::read_dir(&d).expect("read dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|e| e == "csv") {
                let text = std::fs::read_to_string(&path).expect("read csv");
                let mut lines = text.lines();
                let header: Vec<String> = lines
                    .next()
                    .unwrap_or_default()
                    .split(',')
                    .map(String::from)
                    .collect();
                if header.first().map(String::as_str) != Some("t") {
                    continue;
                }
                let rows = lines
                    .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
                    .collect();
                let rel = path
                    .strip_prefix(dir)
                    .expect("under dir")
                    .with_extension("");
                let name = rel.to_string_lossy().replace('\\', "/");
                out.insert(name, Csv { header, rows });
            }
        }
    }
    out
}

//! `kind = "tube-nmpc"` as a user runs it: Section 4.4 with its summary,
//! traces and figures, the tube and the constraints re-checked here from the
//! CSV traces; the App. D and App. E examples; bad input (exit 2, located).

mod common;

use std::path::Path;

use common::csv::Table;
use common::{bad, json, marmot, run_into, scratch, stderr, write};
use serde_json::Value;

const THESIS: &str = "scenarios/thesis/ch4-tube-nmpc.toml";

fn thesis_text() -> String {
    std::fs::read_to_string(common::root().join(THESIS)).expect("thesis scenario")
}

/// The thesis scenario with `from` replaced by `to` (which must occur), written to a scratch file.
fn variant(name: &str, from: &str, to: &str) -> (String, String) {
    let text = thesis_text();
    assert!(text.contains(from), "{from}");
    let text = text.replacen(from, to, 1);
    let dir = scratch(&format!("tube-nmpc-{name}"));
    (write(&dir, "scenario.toml", &text), text)
}

/// A CSV trace as a header and rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let t = Table::read(path);
    (t.header, t.rows)
}

fn column(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("column {name}"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn section_4_4_runs_inside_its_tubes_and_reports_every_field() {
    let (s, out) = run_into("tube-nmpc-thesis", THESIS);
    let written: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("summary.json is JSON");
    assert_eq!(written["agents"], s["agents"]);
    assert_eq!(s["kind"], "tube-nmpc");
    assert_eq!(s["passed"], true);
    let agents = s["agents"].as_array().expect("agents");
    let labels: Vec<&str> = agents
        .iter()
        .map(|a| a["label"].as_str().expect("label"))
        .collect();
    assert_eq!(labels, ["1", "2", "3"]);
    let neighbours: Vec<Value> = agents.iter().map(|a| a["neighbours"].clone()).collect();
    assert_eq!(
        neighbours,
        [
            serde_json::json!(["2"]),
            serde_json::json!(["1", "3"]),
            serde_json::json!(["2"])
        ]
    );
    for a in agents {
        assert!((f(&a["tube_radius"]) - 0.3).abs() < 1e-12);
        for (bound, want) in [
            (&a["tightened_input"]["lower"], -1.075),
            (&a["tightened_input"]["upper"], 1.075),
        ] {
            for v in bound.as_array().expect("bounds") {
                assert!((f(v) - want).abs() < 1e-12, "{v}");
            }
        }
        for (bound, want) in [
            (&a["tightened_state"]["lower"], -4.7),
            (&a["tightened_state"]["upper"], 4.7),
        ] {
            for v in bound.as_array().expect("bounds") {
                assert!((f(v) - want).abs() < 1e-12, "{v}");
            }
        }
        assert!(f(&a["max_tube_deviation"]) <= 0.3 && f(&a["max_tube_deviation"]) > 0.0);
        assert!(f(&a["final_error"]) < 0.2, "{}", a["final_error"]);
        assert!(f(&a["max_neighbour_distance"]) < 5.0);
        assert!(f(&a["min_neighbour_distance"]) > 0.0);
        assert_eq!(a["max_abs_input"].as_array().expect("inputs").len(), 2);
        assert!(a["max_abs_input"]
            .as_array()
            .expect("inputs")
            .iter()
            .all(|u| f(u) <= 2.125));
        assert_eq!(a["violations"]["total"], 0);
        assert_eq!(a["fallbacks"], 0);
    }
    // Ē_1 of the text, in error coordinates.
    let e1 = &agents[0]["tightened_error_set"];
    for (got, want) in e1["lower"]
        .as_array()
        .expect("lower")
        .iter()
        .zip([-4.8206, -5.8155])
    {
        assert!((f(got) - want).abs() < 1e-9, "{got}");
    }
    assert_eq!(s["solver"]["solves"], 300);
    assert_eq!(s["solver"]["fallbacks"], 0);
    for key in ["median_ms", "p95_ms", "max_ms"] {
        assert!(f(&s["solver"][key]) > 0.0, "{key}");
    }
    let constants = s["tube_design"]["constants"].as_array().expect("constants");
    let source = |sym: &str| {
        constants
            .iter()
            .find(|c| c["symbol"] == sym)
            .map(|c| c["source"].clone())
            .unwrap_or(Value::Null)
    };
    assert_eq!(source("L"), "given");
    assert_eq!(source("J_lower"), "given");
    assert_eq!(source("k"), "given");
    assert_eq!(source("tube_radius"), "computed");
    let computed = s["tube_design"]["computed"]
        .as_array()
        .expect("computed design beside");
    let l = computed
        .iter()
        .find(|c| c["symbol"] == "L")
        .expect("computed L");
    assert_eq!(l["source"], "computed");
    assert!(f(&l["value"]) > 3.5, "{l}");
    let notes = s["data_notes"].to_string();
    for needle in [
        "given L = 2.5",
        "gain is refused",
        "0.360555",
        "e_2 <= 1.9",
        "reproduced",
    ] {
        assert!(notes.contains(needle), "{needle}: {notes}");
    }
    for file in [
        "summary.json",
        "traces/agent-1.csv",
        "traces/agent-2.csv",
        "traces/agent-3.csv",
        "traces/solves.csv",
        "figures/fig4.2-errors-agent-1.svg",
        "figures/fig4.3-tube-agent-3.svg",
        "figures/fig4.8-workspace.svg",
        "figures/fig4.9-neighbour-distances.svg",
        "figures/fig4.10-inputs.svg",
    ] {
        assert!(out.join(file).is_file(), "{file}");
    }
    check_traces(&out);
}

/// The tube, the sets and connectivity, re-checked from the CSV traces.
fn check_traces(out: &Path) {
    let traces: Vec<(Vec<String>, Vec<Vec<f64>>)> = (1..=3)
        .map(|i| read_csv(&out.join(format!("traces/agent-{i}.csv"))))
        .collect();
    let targets = [[0.1206, 1.1155], [2.0, 0.0], [0.9, -2.8]];
    for (i, (h, rows)) in traces.iter().enumerate() {
        assert_eq!(rows.len(), 1001);
        let (x1, x2, b1, b2, u1, u2) = (
            column(h, "x1"),
            column(h, "x2"),
            column(h, "xbar1"),
            column(h, "xbar2"),
            column(h, "u1"),
            column(h, "u2"),
        );
        for r in rows {
            let dev = ((r[x1] - r[b1]).powi(2) + (r[x2] - r[b2]).powi(2)).sqrt();
            assert!(
                dev <= 0.3 + 1e-6,
                "agent {}: ‖x − x̄‖ = {dev} at t = {}",
                i + 1,
                r[0]
            );
            assert!(r[x1].abs() <= 5.0 && r[x2].abs() <= 5.0);
            assert!(r[u1].abs() <= 2.125 && r[u2].abs() <= 2.125);
        }
        let last = rows.last().expect("rows");
        let e = ((last[x1] - targets[i][0]).powi(2) + (last[x2] - targets[i][1]).powi(2)).sqrt();
        let first = &rows[0];
        let e0 = ((first[x1] - targets[i][0]).powi(2) + (first[x2] - targets[i][1]).powi(2)).sqrt();
        assert!(e < 0.05 * e0, "agent {}: ‖e‖ from {e0} to {e}", i + 1);
    }
    for (a, b) in [(0, 1), (1, 2)] {
        for (ra, rb) in traces[a].1.iter().zip(&traces[b].1) {
            let d = ((ra[1] - rb[1]).powi(2) + (ra[2] - rb[2]).powi(2)).sqrt();
            assert!(d < 5.0, "agents {} and {} at {d}", a + 1, b + 1);
        }
    }
}

#[test]
fn appendix_examples_run_inside_their_tubes() {
    for (file, agents) in [
        ("scenarios/thesis/appD-second-order.toml", 2),
        ("scenarios/thesis/appE-vehicle.toml", 1),
    ] {
        let o = marmot(&["run", file, "--format", "json"]);
        assert_eq!(o.status.code(), Some(0), "{file}: {}", stderr(&o));
        let s = json(&o);
        assert_eq!(s["agents"].as_array().expect("agents").len(), agents);
        for a in s["agents"].as_array().expect("agents") {
            assert_eq!(a["violations"]["total"], 0, "{file}");
            assert!(
                f(&a["max_tube_deviation"]) <= f(&a["tube_radius"]),
                "{file}"
            );
        }
        assert!(
            s["tube_design"]["computed"].is_null(),
            "{file}: every constant computed"
        );
    }
}

/// `(line, column)` of the `n`-th character of `needle` in `text`, 1-based.
fn position(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("needle");
    let line = text[..at].matches('\n').count() + 1;
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (line, text[start..at].chars().count() + 1)
}

#[test]
fn bad_expression_points_at_its_character() {
    let (path, text) = variant(
        "bad-expr",
        "0.25*x1^2 + u2 + 0.1*u2^3",
        "0.25*x1^2 + u2 + 0.1*y^3",
    );
    let err = bad(&["run", &path]);
    let (line, col) = position(&text, "y^3");
    assert!(
        err.contains(&format!("scenario.toml:{line}:{col}:")),
        "{err}"
    );
    assert!(err.contains("unknown symbol `y`"), "{err}");
}

#[test]
fn unknown_model_is_refused() {
    let (path, text) = variant(
        "unknown-model",
        "[model]\n",
        "[model]\nbuiltin = \"hovercraft\"\n",
    );
    let text = text.replacen("f = [", "# f = [", 1).replacen(
        "\n     \"0.25*x1^2 + u2",
        "\n#     \"0.25*x1^2 + u2",
        1,
    );
    std::fs::write(&path, &text).expect("write");
    let err = bad(&["run", &path]);
    let (line, col) = position(&text, "\"hovercraft\"");
    assert!(
        err.contains(&format!(":{line}:{col}: unknown model `hovercraft`")),
        "{err}"
    );
    assert!(err.contains("section44, damped, auv-error"), "{err}");
}

#[test]
fn empty_tightened_input_set_is_refused_with_the_tube_message() {
    let (path, _) = variant(
        "empty-input",
        "input = { lower = [-2.125, -2.125], upper = [2.125, 2.125] }",
        "input = { lower = [-1.0, -1.0], upper = [1.0, 1.0] }",
    );
    let err = bad(&["run", &path]);
    assert!(
        err.contains("the tube design is refused: input set (4.18b): bound |u_1| <= 1 tightened by k·r = 1.05 becomes empty (short by 0.05)"),
        "{err}"
    );
}

#[test]
fn infeasible_at_time_zero_names_the_agent_and_the_constraint() {
    // Agent 3 starts 4.9 from agent 2: inside the sensing radius 5, so they
    // are neighbours, but beyond the connectivity distance 4.4 left for the
    // nominal trajectories once both tubes are taken off.
    let (path, text) = variant(
        "infeasible",
        "initial = [-2.9, -4.0]",
        "initial = [-2.9, 4.69]",
    );
    let err = bad(&["run", &path]);
    let (line, _) = position(&text, "initial = [-2.5, -0.2]");
    assert!(
        err.contains(&format!(
            ":{}:1: agent 2: the DFHOCP (4.17) is infeasible at t = 0",
            line - 1
        )),
        "located at agent 2's entry: {err}"
    );
    assert!(
        err.contains("connectivity distance to agent 3 at step 1 violated by"),
        "{err}"
    );
}

#[test]
fn unknown_keys_are_refused() {
    let (path, _) = variant("unknown-key", "horizon = 10", "horizon = 10\nhorizn = 3");
    let err = bad(&["run", &path]);
    assert!(err.contains("unknown field `horizn`"), "{err}");
}

/// Remark 4.9: an agent with its own model and tube; the coupling uses both radii.
#[test]
fn heterogeneous_agent_gets_its_own_tube() {
    let own = "[[agents]]\ninitial = [-2.9, -4.0]\ntarget = [0.9, -2.8]\nmodel = { f = [\"0.1*tanh(x2/2) + 0.25*x1^2 + 2*u1\", \"0.25*x1^2 + 1.2*u2\"], w = [\"0.2*sin(t)\", \"0.2*cos(t)\"] }\ntube = { disturbance_bound = 0.2, radius = 0.25 }\n";
    let (path, _) = variant(
        "heterogeneous",
        "[[agents]]\ninitial = [-2.9, -4.0]\ntarget = [0.9, -2.8]\n",
        own,
    );
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    let a = &s["agents"];
    assert!((f(&a[2]["tube_radius"]) - 0.25).abs() < 1e-12);
    assert!(a[0]["tube_design"].is_null());
    let constants = a[2]["tube_design"]["constants"]
        .as_array()
        .expect("own design");
    assert!(constants
        .iter()
        .any(|c| c["symbol"] == "L" && c["source"] == "computed"));
    let link = a[1]["links"]
        .as_array()
        .expect("links")
        .iter()
        .find(|l| l["neighbour"] == "3")
        .expect("2 -> 3")
        .clone();
    assert!(
        (f(&link["max_distance"]) - (5.0 - 0.3 - 0.25)).abs() < 1e-12,
        "{link}"
    );
    assert!(f(&a[2]["max_tube_deviation"]) <= 0.25);
    assert_eq!(a[2]["violations"]["total"], 0);
}

#[test]
fn agent_model_of_other_dimension_is_refused() {
    let own = "[[agents]]\ninitial = [-2.9, -4.0]\ntarget = [0.9, -2.8]\nmodel = { builtin = \"unicycle\" }\n";
    let (path, _) = variant(
        "other-dimension",
        "[[agents]]\ninitial = [-2.9, -4.0]\ntarget = [0.9, -2.8]\n",
        own,
    );
    let err = bad(&["run", &path]);
    assert!(
        err.contains("agent 3: its model has 3 states and 2 inputs"),
        "{err}"
    );
}

//! `kind = "formation"` as a user runs it: the thesis's Section 3.6, a random
//! tree, invalid problems (exit 2, naming the edge or agent), and a run that
//! breaks Assumption 3.1 (exit 1, naming the agent and the time).

mod common;

use common::{bad, json, marmot, run_into, scratch, stderr, stdout, write};

const THESIS: &str = "scenarios/thesis/ch3-formation.toml";

fn thesis_text() -> String {
    std::fs::read_to_string(common::root().join(THESIS)).expect("thesis scenario")
}

/// The thesis scenario with `from` replaced by `to` (which must occur).
fn variant(name: &str, from: &str, to: &str) -> String {
    let text = thesis_text();
    assert!(text.contains(from), "{from}");
    let dir = scratch(&format!("formation-{name}"));
    write(&dir, "scenario.toml", &text.replacen(from, to, 1))
}

#[test]
fn thesis_section_3_6_holds_its_envelopes_and_converges() {
    let (s, out) = run_into("formation-thesis", THESIS);
    assert_eq!(s["edges"], serde_json::json!([[1, 2], [2, 3], [2, 4]]));
    assert_eq!(s["C_col"], serde_json::json!([5.25, 5.25, 5.25]));
    assert_eq!(s["C_con"], serde_json::json!([9.75, 9.75, 9.75]));
    assert_eq!(s["envelope_violations"], 0);
    assert_eq!(s["violations"]["velocity_envelope"], 0);
    assert_eq!(s["samples"], 1001);
    let margin = s["min_envelope_margin"].as_f64().expect("margin");
    assert!(
        margin > 0.0 && margin < 0.0476,
        "{margin}: edge {{2,4}} starts at 1 - 5/5.25"
    );
    assert!(s["min_edge_distance"].as_f64().expect("min") > 1.0);
    assert!(s["max_edge_distance"].as_f64().expect("max") < 4.0);
    for e in s["final_distance_error"].as_array().expect("errors") {
        assert!(
            e.as_f64().expect("e^p").abs() < 0.1,
            "inside rho_p_inf: {e}"
        );
    }
    for e in s["final_orientation_error"].as_array().expect("errors") {
        for c in e.as_array().expect("e^q") {
            assert!(
                c.as_f64().expect("e^q").abs() < 0.1,
                "inside rho_q_inf: {c}"
            );
        }
    }
    assert_eq!(s["max_abs_input"].as_array().expect("inputs").len(), 4);
    let notes = s["data_notes"].to_string();
    assert!(
        notes.contains("{3, 4}") && notes.contains("not a tree"),
        "{notes}"
    );
    for file in [
        "summary.json",
        "edges.csv",
        "agents.csv",
        "fig3.2-distance-errors.svg",
        "fig3.3-orientation-errors.svg",
        "fig3.4-edge-distances.svg",
        "fig3.5-velocity-errors.svg",
        "fig3.6-inputs.svg",
        "fig3.5-velocity-errors-agent-1.svg",
        "fig3.5-velocity-errors-agent-4.svg",
    ] {
        assert!(out.join(file).is_file(), "{file}");
    }
    let edges_csv = std::fs::read_to_string(out.join("edges.csv")).expect("csv");
    assert_eq!(edges_csv.lines().count(), 1002);
}

#[test]
fn the_run_warns_about_the_sensing_edges_on_standard_error() {
    let path = variant("text", "duration = 10.0", "duration = 0.5");
    let o = marmot(&["run", &path]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("warning: the sensing radii give the edges {1, 2} {2, 3} {2, 4} {3, 4}"),
        "{err}"
    );
    assert!(!stdout(&o).contains("warning"), "{}", stdout(&o));
}

/// Exit 2 with every message fragment in `wanted`.
fn invalid(name: &str, from: &str, to: &str, wanted: &[&str]) {
    let err = bad(&["run", &variant(name, from, to)]);
    for w in wanted {
        assert!(err.contains(w), "{name}: missing `{w}` in\n{err}");
    }
}

#[test]
fn invalid_problems_name_the_edge_or_agent() {
    invalid(
        "cycle",
        "edges = [[1, 2], [2, 3], [2, 4]]",
        "edges = [[1, 2], [2, 3], [2, 4], [3, 4]]",
        &["edge {3, 4} closes a cycle", "Assumption 3.2"],
    );
    invalid(
        "sensing",
        "edges = [[1, 2], [2, 3], [2, 4]]",
        "",
        &["edge {3, 4} closes a cycle"],
    );
    invalid(
        "disconnected",
        "edges = [[1, 2], [2, 3], [2, 4]]",
        "edges = [[1, 2], [2, 3]]",
        &["agent 4 is not connected"],
    );
    invalid(
        "unknown-agent",
        "edges = [[1, 2], [2, 3], [2, 4]]",
        "edges = [[1, 2], [2, 3], [2, 5]]",
        &["edge {2, 5}", "1..4"],
    );
    invalid(
        "d-des",
        "\nd_des = 2.5",
        "\nd_des = 0.8",
        &["edge {1, 2}: need d_col < d_des < d_con", "d_des = 0.8"],
    );
    invalid(
        "rho-q0",
        "rho_q0 = \"pi/2\"",
        "rho_q0 = 1.0",
        &[
            "edge {1, 2}: orientation error component 3",
            "-1.047198",
            "(3.13b)",
        ],
    );
    invalid(
        "collision",
        "position = [2, 3, 2.5]",
        "position = [2, 2.5, 2.2]",
        &["edge {2, 4}: initial distance 0.538516", "(3.3)"],
    );
    invalid(
        "pitch",
        "{ position = [2, 4, 4], orientation = [0, 0, 0] }",
        "{ position = [2, 4, 4], orientation = [0, 1.565, 0] }",
        &["agent 3: pitch", "Assumption 3.1"],
    );
    invalid(
        "c-con",
        "\nC_con = 9.75",
        "\nC_con = 4.0",
        &[
            "edge {1, 2}: initial distance error e^p(0) = 5.75",
            "(3.13a)",
        ],
    );
    invalid(
        "gamma",
        "gamma = 5.0",
        "gamma = -1",
        &["agent 1: gamma must be positive"],
    );
    invalid(
        "angle",
        "q_des = [\"pi/4\", 0, \"pi/3\"]",
        "q_des = [\"pi/4\", 0, \"tau/3\"]",
        &["scenario.toml:", "`tau/3` is not an angle"],
    );
    invalid(
        "rho-v0",
        "rho0 = { times = 2.0, plus = 0.5 }",
        "rho0 = 0.3",
        &[
            "agent 2: velocity error component 2 is e^v(0) = 14.92",
            "±rho_v0 = ±0.3",
        ],
    );
    invalid(
        "rho-v-inf",
        "rho0 = { times = 2.0, plus = 0.5 }",
        "rho0 = 0.05",
        &["velocity performance functions: rho_v_inf must be in (0, rho_v0), got 0.1"],
    );
    invalid(
        "rtol",
        "rtol = 1e-6",
        "rtol = -1e-6",
        &["scenario.toml:", "simulation.rtol must be positive"],
    );
    invalid(
        "unknown-key",
        "gamma = 5.0",
        "gamma = 5.0\ngain = 1",
        &["scenario.toml:", "unknown field `gain`"],
    );
    invalid(
        "mass",
        "mass = [0.1, 1.0]",
        "mass = [0.0, 1.0]",
        &["range [0, 1]: need 0 < lo <= hi"],
    );
}

#[test]
fn given_constants_that_differ_from_3_12_are_noted() {
    let path = variant("c-col-note", "\nC_col = 5.25", "\nC_col = 5.2");
    let o = marmot(&["run", &path, "--format", "json"]);
    let s = json(&o);
    assert!(
        s["data_notes"]
            .to_string()
            .contains("C_col = 5.2 differs from (3.12a)"),
        "{}",
        s["data_notes"]
    );
    assert_eq!(s["C_col"][0], 5.2);
}

/// On a chain 1-2-3-4, pitch differences of 1.2 rad per edge add up to 3.6
/// rad: no configuration keeps every |θ| < π/2, and validation says so.
#[test]
fn a_formation_that_needs_a_singular_pitch_is_invalid() {
    let text = thesis_text()
        .replacen(
            "edges = [[1, 2], [2, 3], [2, 4]]",
            "edges = [[1, 2], [2, 3], [3, 4]]",
            1,
        )
        .replacen("position = [2, 3, 2.5]", "position = [4, 5, 5]", 1)
        .replacen("q_des = [\"pi/4\", 0, \"pi/3\"]", "q_des = [0, 1.2, 0]", 1);
    let dir = scratch("formation-pitch-chain");
    let path = write(&dir, "scenario.toml", &text);
    let o = marmot(&["run", &path]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("θ_4 − θ_1 = 3.600000 rad") && err.contains("π − 2ε = 3.121593"),
        "{err}"
    );
}

/// On the thesis's star, pitch differences of 1.25 rad fit (range 2.5 rad),
/// but the decentralized law keeps the team's mean pitch near 0, which puts
/// agent 1 at −1.5625 rad, past π/2 − ε: the run stops and says where.
#[test]
fn a_run_reaching_the_pitch_singularity_stops_with_exit_1() {
    let path = variant(
        "pitch-run",
        "q_des = [\"pi/4\", 0, \"pi/3\"]",
        "q_des = [0, 1.25, 0]",
    );
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let s = json(&o);
    let stopped = s["stopped"].as_str().expect("stopped");
    assert!(
        stopped.contains("agent 1: pitch θ = -1.56")
            && stopped.contains("Assumption 3.1")
            && stopped.contains("at t = 0.6"),
        "{stopped}"
    );
    assert_eq!(s["passed"], false);
    assert!(s["simulated_time"].as_f64().expect("time") < 1.0);
}

#[test]
fn a_random_tree_of_ten_agents() {
    let path = common::root().join("scenarios/formation-random-10.toml");
    let text = std::fs::read_to_string(&path).expect("scenario");
    let dir = scratch("formation-random-10");
    let short = write(
        &dir,
        "scenario.toml",
        &text.replacen("duration = 10.0", "duration = 3.0", 1),
    );
    let o = marmot(&["run", &short, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["edges"].as_array().expect("edges").len(), 9);
    assert_eq!(s["envelope_violations"], 0);
    assert_eq!(s["data_notes"], serde_json::json!([]));
}

/// Per-edge `d_des`/`q_des` and per-agent `gamma` override the defaults.
#[test]
fn per_edge_and_per_agent_overrides() {
    let text = thesis_text()
        .replacen(
            "edges = [[1, 2], [2, 3], [2, 4]]",
            "edges = [[1, 2], { edge = [2, 3], d_des = 2.0, q_des = [0, 0, \"-pi/6\"] }, [2, 4]]",
            1,
        )
        .replacen("\nC_col = 5.25\nC_con = 9.75", "", 1)
        .replacen(
            "{ position = [2, 4, 4], orientation = [0, 0, 0] }",
            "{ position = [2, 4, 4], orientation = [0, 0, 0], gamma = 10 }",
            1,
        )
        .replacen("duration = 10.0", "duration = 6.0", 1);
    let dir = scratch("formation-overrides");
    let path = write(&dir, "scenario.toml", &text);
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["d_des"], serde_json::json!([2.5, 2.0, 2.5]));
    assert_eq!(s["C_col"], serde_json::json!([5.25, 3.0, 5.25]));
    assert_eq!(s["gamma"], serde_json::json!([5.0, 5.0, 10.0, 5.0]));
    assert_eq!(s["envelope_violations"], 0);
    let d = s["final_distance"][1].as_f64().expect("distance");
    assert!((d - 2.0).abs() < 0.01, "{d}");
    let yaw = s["final_orientation_error"][1][2].as_f64().expect("e^q");
    assert!(yaw.abs() < 0.1, "{yaw}");
}

/// `simulation.integrator = "rosenbrock"` runs the linearly implicit method
/// on the thesis team: the same verdict, and final distance errors within
/// 1e-3 m of the default Dormand–Prince run; an unknown method is refused.
#[test]
fn the_linearly_implicit_integrator_agrees_with_dormand_prince() {
    let run = |name: &str, path: &str| {
        let o = marmot(&["run", path, "--format", "json"]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        json(&o)
    };
    let explicit = run("dopri5", &common::root().join(THESIS).to_string_lossy());
    let path = variant(
        "rosenbrock",
        "atol = 1e-8",
        "atol = 1e-8\nintegrator = \"rosenbrock\"",
    );
    let implicit = run("rosenbrock", &path);
    let method = &implicit["integrator"];
    assert_eq!(method["method"], "Rosenbrock-W ROS34PW2");
    assert!(method["jacobians"].as_u64().expect("jacobians") > 0);
    assert_eq!(explicit["integrator"]["jacobians"], 0);
    assert_eq!(implicit["envelope_violations"], 0);
    assert_eq!(implicit["samples"], explicit["samples"]);
    let finals = |s: &serde_json::Value| -> Vec<f64> {
        let e = s["final_distance_error"].as_array().expect("errors");
        e.iter().map(|v| v.as_f64().expect("e^p")).collect()
    };
    for (a, b) in finals(&explicit).iter().zip(finals(&implicit)) {
        assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    }
    invalid(
        "integrator",
        "atol = 1e-8",
        "atol = 1e-8\nintegrator = \"euler\"",
        &["scenario.toml:", "unknown variant `euler`"],
    );
}

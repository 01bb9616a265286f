//! `kind = "coupled-abstraction"` as a user runs it: Section 6.6 with its
//! summary and files, invalid files (exit 2, located), and tasks the
//! coupling makes unsatisfiable (exit 1).

mod common;

use common::{bad, json, marmot, run_into, scratch, stderr, stdout, write};

const THESIS: &str = "scenarios/thesis/ch6-five-agents.toml";

fn thesis_text() -> String {
    std::fs::read_to_string(common::root().join(THESIS)).expect("thesis scenario")
}

/// The thesis scenario with `from` replaced by `to` (which must occur).
fn variant(name: &str, from: &str, to: &str) -> String {
    let text = thesis_text();
    assert!(text.contains(from), "{from}");
    let dir = scratch(&format!("coupled-{name}"));
    write(&dir, "scenario.toml", &text.replacen(from, to, 1))
}

/// The times of the letters of a word (prefix then cycle) holding `service`.
fn times_with(word: &serde_json::Value, service: &str) -> Vec<f64> {
    let mut letters: Vec<&serde_json::Value> =
        word["prefix"].as_array().expect("prefix").iter().collect();
    letters.extend(word["cycle"].as_array().expect("cycle"));
    letters
        .iter()
        .filter(|l| {
            l["props"]
                .as_array()
                .expect("props")
                .iter()
                .any(|p| p == service)
        })
        .map(|l| {
            let t: Vec<f64> = l["time"]
                .as_str()
                .expect("time")
                .split('/')
                .map(|x| x.parse().expect("number"))
                .collect();
            t.iter().skip(1).fold(t[0], |a, b| a / b)
        })
        .collect()
}

#[test]
fn thesis_section_6_6_synthesises_and_verifies_the_closed_loop() {
    // The file explores two layers of T_p (428,415 tuples, about 25 s in a
    // debug build); one layer keeps this test CI-sized.
    let one_layer = variant(
        "thesis-one-layer",
        "max_product_states = 500000",
        "max_product_states = 100000",
    );
    let (s, out) = run_into("coupled-thesis", &one_layer);
    assert_eq!(s["kind"], "coupled-abstraction");
    assert_eq!(
        s["edges"],
        serde_json::json!([[1, 2], [2, 3], [3, 4], [4, 5]])
    );
    let c = &s["constants"];
    // The path of five: λ2 = 2 - 2cos(π/5), K2 = 2√5·4·sqrt(λ_max)/λ2².
    let pi = std::f64::consts::PI;
    let (l2, lmax) = (
        2.0 - 2.0 * (pi / 5.0).cos(),
        2.0 - 2.0 * (4.0 * pi / 5.0).cos(),
    );
    let k2 = 2.0 * 5f64.sqrt() * 4.0 * lmax.sqrt() / (l2 * l2);
    let num = |v: &serde_json::Value| v.as_f64().expect("number");
    assert!((num(&c["K2"]) - k2).abs() < 1e-9 * k2);
    assert!((num(&c["R_bar"]) - 1.01 * k2 * 1e4).abs() < 1e-6 * k2 * 1e4);
    assert!((num(&c["M"]) - 2f64.sqrt() * num(&c["R_bar"])).abs() < 1e-6 * num(&c["M"]));
    assert!((num(&c["L1"]) - 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(num(&c["L2"]), 2.0);
    assert!((num(&c["L"]) - 14.0).abs() < 1e-12);
    let (lo, hi) = (num(&c["dt_interval"][0]), num(&c["dt_interval"][1]));
    assert!(lo < 1e-4 && 1e-4 < hi && hi < 1.95e-4, "[{lo}, {hi}]");
    assert!(num(&c["ball_radius"]) > 0.099 && num(&c["ball_radius"]) < 0.101);
    for b in c["input_bounds"].as_array().expect("bounds") {
        assert!(num(b) <= 1e4);
    }
    // Table 6.1 analogue: layer 1 is the product of the agents' successor sets.
    let table = s["product"]["table"].as_array().expect("table");
    let first: u64 = s["per_agent"]
        .as_array()
        .expect("agents")
        .iter()
        .map(|a| a["successors_of_initial"].as_u64().expect("count"))
        .product();
    assert_eq!(table[0]["reachable_states"].as_u64(), Some(first));
    assert_eq!(table[0]["thesis_reachable_states"], 4);
    assert_eq!(s["product"]["stopped_at_step"], 2);
    for a in s["per_agent"].as_array().expect("agents") {
        assert_eq!(a["cells"], s["cells"]["count"]);
        assert!(a["transitions_explored"].as_u64().expect("count") >= 5);
    }
    // The runs and words: every agent's word meets its windows.
    assert_eq!(s["synthesis"]["method"], "selection");
    let runs = s["synthesis"]["runs"].as_array().expect("runs");
    let within = |agent: usize, service: &str, a: f64, b: f64| {
        let times = times_with(&runs[agent]["word"], service);
        assert!(
            times.iter().any(|&t| a - 1e-12 <= t && t <= b + 1e-12),
            "agent {}: {service} at {times:?}",
            agent + 1
        );
    };
    within(0, "meet12", 0.0012, 0.0017);
    within(1, "meet21", 0.0012, 0.0017);
    within(2, "meet35", 0.0015, 0.0018);
    within(3, "grey1", 0.0001, 0.0005);
    within(3, "grey2", 0.0007, 0.0012);
    within(4, "meet53", 0.0012, 0.0018);
    assert!(times_with(&runs[0]["word"], "obs1").is_empty());
    assert!(times_with(&runs[4]["word"], "obs2").is_empty());
    // The closed loop: verified, within v_max, and the service words read
    // off the continuous positions meet the same windows.
    let v = &s["verification"];
    assert_eq!(v["passed"], true);
    for u in v["max_input"].as_array().expect("inputs") {
        assert!(num(u) <= 1e4);
    }
    let words = v["service_words"].as_array().expect("words");
    let t = times_with(&words[0], "meet12");
    assert!(
        t.iter().any(|&t| (0.0012..=0.0017 + 1e-12).contains(&t)),
        "{t:?}"
    );
    for f in [
        "summary.json",
        "traces/closed_loop.csv",
        "traces/runs.csv",
        "figures/cells.svg",
        "figures/reachable.svg",
        "figures/runs.svg",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|_| panic!("{f} written"));
        assert!(!text.is_empty(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("traces/closed_loop.csv")).expect("trace");
    assert!(csv.starts_with("t,x1_1,x1_2,x2_1"));
    let steps = v["steps_simulated"].as_u64().expect("steps") as usize;
    assert_eq!(csv.lines().count(), 1 + 1 + 8 * steps);
}

#[test]
fn invalid_scenarios_exit_2_with_their_location() {
    let cases = [
        (
            "thesis-dt",
            "\ndt = 1e-4\n",
            "\ndt = 0.1\n",
            vec![":39:1:", "violates (6.9)", "[τ-, τ+]"],
        ),
        (
            "unknown-key",
            "\nv_max = 1e4\n",
            "\nv_maxx = 1e4\n",
            vec![":40:1:", "unknown field `v_maxx`"],
        ),
        (
            "foreign-service",
            "formula = \"F[0.0012,0.0017] meet21\"",
            "formula = \"F[0.0012,0.0017] meet12\"",
            vec![":100:11:", "agent 2", "`meet12`", "meet21"],
        ),
        (
            "bad-agent-number",
            "services = { 4 = [\"grey1\"] }",
            "services = { 9 = [\"grey1\"] }",
            vec![":68:1:", "agent number 1..=5", "`9`"],
        ),
        (
            "outside",
            "position = [4, -5]",
            "position = [40, -5]",
            vec![":113:1:", "agent 5", "outside the region of interest"],
        ),
        (
            "bad-formula",
            "formula = \"F[0.0015,0.0018] meet35\"",
            "formula = \"F[0.0018,0.0015] meet35\"",
            vec![":105:", "agent 3"],
        ),
        (
            "self-loop",
            "edges = [[1, 2], [2, 3], [3, 4], [4, 5]]",
            "edges = [[1, 2], [2, 3], [3, 4], [4, 5], [5, 5]]",
            vec!["edge {5, 5} is a self-loop"],
        ),
        (
            "disconnected",
            "edges = [[1, 2], [2, 3], [3, 4], [4, 5]]",
            "edges = [[1, 2], [3, 4], [4, 5]]",
            vec!["agent 3 cannot be reached from agent 1"],
        ),
        (
            "shared-service",
            "services = { 4 = [\"grey2\"] }",
            "services = { 4 = [\"grey2\"], 5 = [\"grey1\"] }",
            vec![":74:1:", "`grey1` is offered to agents 4 and 5"],
        ),
        (
            "overlap",
            "hi = [7.2, 1.8]",
            "hi = [7.2, 2.8]",
            vec![":74:1:", "regions `grey 1` and `grey 2` overlap"],
        ),
        (
            "3-d position",
            "position = [4, -5]",
            "position = [4, -5, 1]",
            vec![
                ":113:1:",
                "agent 5",
                "position has 3 coordinates, expected 2",
            ],
        ),
        (
            "3-d region",
            "lo = [6.2, 1.2]",
            "lo = [6.2, 1.2, 0]",
            vec![
                ":74:1:",
                "region `grey 2`",
                "lo has 3 coordinates, expected 2",
            ],
        ),
        (
            "flat region",
            "hi = [7.2, 1.8]",
            "hi = [7.2, 1.1]",
            vec![":74:1:", "`grey 2`: on coordinate 2", "1.2", "1.1"],
        ),
        (
            "3-d roi",
            "hi = [8, 7]",
            "hi = [8, 7, 1]",
            vec![":39:1:", "got 2 and 3"],
        ),
    ];
    for (name, from, to, wanted) in cases {
        let err = bad(&["run", &variant(name, from, to)]);
        for w in wanted {
            assert!(err.contains(w), "{name}: missing `{w}` in\n{err}");
        }
    }
}

/// Agent 4 must reach grey 2 by step 3 (0.3 ms): 1.2 away at one cell
/// (0.175) per step it needs 7 steps, so no run of T_p satisfies φ4 and
/// the centralised product says so: exit 1.
#[test]
fn an_unreachable_deadline_is_unsatisfiable() {
    let two = unreachable_deadline();
    let dir = scratch("coupled-unsat");
    let path = write(&dir, "scenario.toml", &two);
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["synthesis"]["method"], "none");
    assert!(s["synthesis"]["centralized_states"].as_u64().expect("ran") > 0);
}

/// The same task with a state limit too small for the centralised product:
/// exit 2, and the message says that satisfiability is undecided and which
/// limit to raise.
#[test]
fn an_unexplored_centralised_product_leaves_satisfiability_undecided() {
    let dir = scratch("coupled-undecided");
    let path = write(&dir, "scenario.toml", &unreachable_deadline());
    let err = bad(&["run", &path, "--max-states", "3000"]);
    for w in [
        "satisfiability undecided",
        "centralised product",
        "3000 states",
        "`max_states`",
        "`--max-states`",
    ] {
        assert!(err.contains(w), "missing `{w}` in\n{err}");
    }
}

/// The scenario of [`an_unreachable_deadline_is_unsatisfiable`], with two
/// agents only, so that the centralised product stays small.
fn unreachable_deadline() -> String {
    let text = thesis_text()
        .replacen(
            "F[0.0001,0.0005] grey1 && F[0.0007,0.0012] grey2",
            "F[0,0.0003] grey2",
            1,
        )
        .replacen("selections = 10", "selections = 1", 1);
    two_agent_variant(&text)
}

/// Agents 3 and 4 of the thesis scenario alone (agent 4 renumbered 2),
/// two layers of `T_p` explored, to keep the tests CI-sized.
fn two_agent_variant(text: &str) -> String {
    let start = text.find("[[regions]]").expect("regions");
    let header = text[..start]
        .replacen(
            "edges = [[1, 2], [2, 3], [3, 4], [4, 5]]",
            "edges = [[1, 2]]",
            1,
        )
        .replacen(
            "lo = [-4, -7]\nhi = [8, 7]",
            "lo = [5, 0]\nhi = [7.5, 3.5]",
            1,
        )
        .replacen("product_steps = 15", "product_steps = 2", 1);
    format!(
        "{header}[[regions]]\nname = \"grey 2\"\nlo = [6.2, 1.2]\nhi = [7.2, 1.8]\nservices = {{ 2 = [\"grey2\"] }}\n\n\
         [[regions]]\nname = \"goal\"\nlo = [5, 3]\nhi = [5.5, 3.5]\nservices = {{ 1 = [\"goal\"] }}\n\n\
         [[agents]]\nposition = [5.6, 3]\nformula = \"F[0,0.001] goal\"\n\n\
         [[agents]]\nposition = [6, 3]\nformula = \"F[0,0.0003] grey2\"\n"
    )
}

/// Two agents of the thesis scenario with reachable goals: agent 1 the
/// goal next to it, agent 2 grey 2 (1.2 away, 7 steps of 1e-4).
fn two_agent_satisfiable() -> String {
    two_agent_variant(&thesis_text()).replacen("F[0,0.0003] grey2", "F[0,0.001] grey2", 1)
}

#[test]
fn the_semantics_option_overrides_the_file() {
    let dir = scratch("coupled-semantics");
    let path = write(&dir, "scenario.toml", &two_agent_satisfiable());
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json(&o)["semantics"], serde_json::json!(["weak"]));
    common::schema::assert_matches_schema(&json(&o));
    let o = marmot(&["run", &path, "--format", "json", "--semantics", "strict"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(json(&o)["semantics"], serde_json::json!(["strict"]));
}

/// The words of summary.json are in the word format of `marmot check
/// --word`, and the monitor (not the synthesis) finds each satisfies its task.
#[test]
fn the_written_words_satisfy_their_formulas_by_marmot_check() {
    let dir = scratch("coupled-words");
    let path = write(&dir, "scenario.toml", &two_agent_satisfiable());
    let o = marmot(&["run", &path, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    let runs = s["synthesis"]["runs"].as_array().expect("runs");
    let words = s["verification"]["service_words"]
        .as_array()
        .expect("words");
    for (i, formula) in ["F[0,0.001] goal", "F[0,0.001] grey2"].iter().enumerate() {
        for (kind, word) in [("run", &runs[i]["word"]), ("loop", &words[i])] {
            let file = write(&dir, &format!("{kind}{i}.json"), &word.to_string());
            let c = marmot(&["check", "--formula", formula, "--word", &file]);
            assert_eq!(c.status.code(), Some(0), "{kind} {i}: {}", stderr(&c));
            assert!(stdout(&c).starts_with("satisfied"), "{}", stdout(&c));
        }
    }
}

/// `dt` is a time value: an exact string reads as the number it names.
#[test]
fn the_time_step_may_be_written_as_a_string() {
    let text = two_agent_satisfiable();
    assert!(text.contains("\ndt = 1e-4\n"));
    for dt in ["\"1/10000\"", "\"0.0001\""] {
        let dir = scratch("coupled-dt-string");
        let path = write(
            &dir,
            "scenario.toml",
            &text.replacen("\ndt = 1e-4\n", &format!("\ndt = {dt}\n"), 1),
        );
        let o = marmot(&["run", &path, "--format", "json"]);
        assert_eq!(o.status.code(), Some(0), "{dt}: {}", stderr(&o));
        assert_eq!(json(&o)["constants"]["dt"], 1e-4);
    }
}

/// The `(attribute, value)` pairs of every `<tag ...>` element of `svg`, in order.
fn elements<'a>(svg: &'a str, tag: &str) -> Vec<(usize, Vec<(&'a str, &'a str)>)> {
    let open = format!("<{tag} ");
    svg.match_indices(&open)
        .map(|(at, _)| {
            let body = &svg[at + open.len()..];
            let body = &body[..body.find('>').expect("element ends")];
            let attrs = body
                .split('"')
                .collect::<Vec<_>>()
                .chunks(2)
                .filter(|c| c.len() == 2)
                .map(|c| (c[0].trim().trim_end_matches('='), c[1]))
                .collect();
            (at, attrs)
        })
        .collect()
}

fn attr<'a>(e: &[(&'a str, &'a str)], name: &str) -> &'a str {
    e.iter().find(|a| a.0 == name).map_or("", |a| a.1)
}

/// The maps draw every cell, use one scale on both axes, fill the regions
/// in a colour no agent has, and draw the runs' markers over the trajectories.
#[test]
fn the_maps_show_the_cells_at_equal_scales_with_the_runs_on_top() {
    let dir = scratch("coupled-maps-scenario");
    let path = write(&dir, "scenario.toml", &two_agent_satisfiable());
    let (s, out) = run_into("coupled-maps", &path);
    let read = |f: &str| std::fs::read_to_string(out.join(f)).expect("figure");
    let cells = read("figures/cells.svg");
    let outlines: Vec<_> = elements(&cells, "rect")
        .into_iter()
        .filter(|(_, e)| attr(e, "fill") == "none")
        .collect();
    let count = s["cells"]["count"].as_u64().expect("count") as usize;
    assert!(outlines.len() >= count, "{} < {count}", outlines.len());
    let runs = read("figures/runs.svg");
    let rects = elements(&runs, "rect");
    let size = |e: &[(&str, &str)]| {
        let n = |k| attr(e, k).parse::<f64>().expect("pixels");
        (n("width"), n("height"))
    };
    // The largest outline is the region of interest, [5, 7.5] × [0, 3.5].
    let (w, h) = rects
        .iter()
        .filter(|(_, e)| attr(e, "fill") == "none")
        .map(|(_, e)| size(e))
        .fold((0.0, 0.0), |a, b| if b.0 * b.1 > a.0 * a.1 { b } else { a });
    assert!(((w / h) / (2.5 / 3.5) - 1.0).abs() < 0.01, "{w} × {h}");
    let fills: Vec<&str> = rects
        .iter()
        .map(|(_, e)| attr(e, "fill"))
        .filter(|f| *f != "none" && *f != "#FFFFFF")
        .collect();
    assert!(!fills.is_empty(), "the regions are filled");
    let lines = elements(&runs, "polyline");
    let trajectories: Vec<_> = lines
        .iter()
        .filter(|(_, e)| attr(e, "stroke-width") == "2")
        .collect();
    assert!(!trajectories.is_empty());
    for (_, t) in &trajectories {
        assert!(
            !fills.contains(&attr(t, "stroke")),
            "{:?}",
            attr(t, "stroke")
        );
    }
    let markers = elements(&runs, "circle");
    assert!(!markers.is_empty(), "the runs are marked");
    assert!(
        markers[0].0 > trajectories[0].0,
        "markers over the trajectories"
    );
}

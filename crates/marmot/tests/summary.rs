//! For CI and scripts: every command's JSON starts with the common header and
//! matches its kind's JSON Schema (docs/schemas/, checked by the `jsonschema`
//! crate), and `--junit` writes one test case per check, read back here by
//! an independent XML parser (`roxmltree`) and compared with summary.json.

mod common;

use std::collections::BTreeSet;

use common::schema::assert_matches_schema;
use common::{json, marmot, root, scratch, stderr, stdout, write};
use serde_json::Value;

const HEADER: [&str; 10] = [
    "format_version",
    "marmot_version",
    "command",
    "kind",
    "inputs",
    "semantics",
    "seeds",
    "passed",
    "exit_code",
    "wall_time_s",
];

fn run_json(args: &[&str], code: i32) -> Value {
    let o = marmot(args);
    assert_eq!(o.status.code(), Some(code), "{args:?}: {}", stderr(&o));
    json(&o)
}

fn assert_header(s: &Value, command: &str, code: i32) {
    let keys: Vec<&str> = s
        .as_object()
        .expect("an object")
        .keys()
        .map(String::as_str)
        .collect();
    assert_eq!(keys[..HEADER.len()], HEADER, "the header comes first");
    assert_eq!(s["command"], command);
    assert_eq!(s["exit_code"], code);
    assert_eq!(s["passed"], code == 0);
    assert_eq!(s["marmot_version"], env!("CARGO_PKG_VERSION"));
    assert_matches_schema(s);
}

/// sha256sum's answer for `path`, an independent implementation of the hash.
fn sha256sum(path: &str) -> String {
    let o = std::process::Command::new("sha256sum")
        .arg(path)
        .current_dir(root())
        .output()
        .expect("sha256sum runs");
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .next()
        .expect("a digest")
        .to_string()
}

#[test]
fn every_command_writes_the_header_and_matches_its_schema() {
    let ex21 = "scenarios/thesis/ex2.1-wts-runs.toml";
    let s = run_json(&["run", ex21, "--format", "json"], 0);
    assert_header(&s, "run", 0);
    assert_eq!(s["kind"], "monitor");
    assert_eq!(s["inputs"][0]["path"], ex21);
    assert_eq!(s["inputs"][0]["sha256"], sha256sum(ex21));
    assert_eq!(s["semantics"], serde_json::json!(["weak", "strict"]));

    let plan = "scenarios/thesis/ex5.1-timed-plan.toml";
    let s = run_json(&["run", plan, "--format", "json"], 0);
    assert_header(&s, "run", 0);
    assert_eq!(s["kind"], "timed-plan");

    let word = "examples/w2.json";
    let formula = "G (red -> G[0,2] !red)";
    let s = run_json(
        &["check", "-f", formula, "--word", word, "--format", "json"],
        1,
    );
    assert_header(&s, "check", 1);
    assert_eq!(s["inputs"][0]["role"], "word");
    assert_eq!(s["inputs"][0]["sha256"], sha256sum(word));
    let s = run_json(
        &[
            "check",
            "-f",
            "F[2,5] green",
            "--wts",
            "examples/ex2.1.toml",
            "--run",
            "r1",
            "--format",
            "json",
        ],
        0,
    );
    assert_header(&s, "check", 0);
    assert_eq!(s["inputs"][0]["role"], "wts");
    let s = run_json(
        &[
            "check",
            "-f",
            formula,
            "--word",
            "examples/trace.json",
            "--format",
            "json",
        ],
        3,
    );
    assert_header(&s, "check", 3);

    let s = run_json(
        &[
            "translate",
            "-f",
            formula,
            "--semantics",
            "strict",
            "--format",
            "json",
        ],
        0,
    );
    assert_header(&s, "translate", 0);
    assert_eq!(s["semantics"], serde_json::json!(["strict"]));
    assert_eq!(s["inputs"], serde_json::json!([]));
    let s = run_json(
        &[
            "collective",
            "--words",
            "examples/my-words.json",
            "--format",
            "json",
        ],
        0,
    );
    assert_header(&s, "collective", 0);
    let s = run_json(&["formula", formula, "--nnf", "--format", "json"], 0);
    assert_header(&s, "formula", 0);
    assert_eq!(s["semantics"], serde_json::json!([]));
}

#[test]
fn summary_json_on_disk_is_what_json_prints() {
    let dir = scratch("summary-header");
    let out = dir.join("out");
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex2.1-wts-runs.toml",
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let s: Value = serde_json::from_str(&text).expect("JSON");
    assert_header(&s, "run", 0);
    assert!(
        text.trim_start().starts_with("{\n  \"format_version\": 1,"),
        "{text}"
    );
}

#[test]
fn a_schema_rejects_a_summary_that_lost_a_header_key() {
    let mut s = run_json(&["formula", "p U[1,2] q", "--format", "json"], 0);
    s.as_object_mut().expect("object").remove("exit_code");
    let caught = std::panic::catch_unwind(|| assert_matches_schema(&s));
    assert!(caught.is_err(), "the schema must require exit_code");
}

#[test]
fn the_tube_nmpc_schema_holds_every_key_with_its_type() {
    let s = run_json(
        &[
            "run",
            "scenarios/thesis/ch4-tube-nmpc.toml",
            "--quiet",
            "--format",
            "json",
        ],
        0,
    );
    assert_matches_schema(&s);
    let broken = |what: &str, edit: &dyn Fn(&mut Value)| {
        let mut t = s.clone();
        edit(&mut t);
        let caught = std::panic::catch_unwind(|| assert_matches_schema(&t));
        assert!(caught.is_err(), "the schema must refuse {what}");
    };
    broken("a lost solver status", &|t| {
        t["solver"]["statuses"]
            .as_object_mut()
            .expect("statuses")
            .remove("converged");
    });
    broken("a radius as text", &|t| {
        t["agents"][0]["tube_radius"] = "0.3".into()
    });
    broken("a box without its upper corner", &|t| {
        t["tube_design"]["state_set"]
            .as_object_mut()
            .expect("box")
            .remove("upper");
    });
    broken("a key no run writes", &|t| {
        t["simulation"]["steps"] = 3.into()
    });
    broken("a computed constant without its method", &|t| {
        let constants = t["tube_design"]["constants"]
            .as_array_mut()
            .expect("constants");
        let computed = constants
            .iter_mut()
            .find(|c| c["source"] == "computed")
            .expect("one");
        computed.as_object_mut().expect("constant").remove("method");
    });
}

/// The closed objects of each kind's schema, as JSON pointers into a
/// summary: each matches as written and is refused with one key more.
#[test]
fn closed_schema_objects_refuse_an_unknown_key() {
    let runs: [(&[&str], i32, &[&str]); 10] = [
        (
            &["run", "scenarios/navigation-tube.toml", "--quiet"],
            0,
            &[
                "",
                "/plans/0",
                "/algorithm3",
                "/algorithm3/rounds/0",
                "/algorithm3/maneuvers/0",
                "/algorithm3/robots/0",
                "/solver",
                "/solver/applied",
                "/tube/0",
                "/timing",
            ],
        ),
        (
            &["run", "scenarios/thesis/ex2.1-wts-runs.toml"],
            0,
            &["", "/checks/0", "/counts"],
        ),
        (
            &["run", "scenarios/thesis/ex5.1-timed-plan.toml"],
            0,
            &[
                "",
                "/agents/0",
                "/stats",
                "/stats/agents/agent1",
                "/stats/agents/agent1/automaton",
                "/stats/agents/agent1/local_product",
                "/stats/team_automaton",
                "/stats/global_product",
                "/stats/time_s",
                "/runs/agent1",
                "/runs/agent1/prefix/0",
            ],
        ),
        (
            &["check", "-f", "F red", "--word", "examples/w2.json"],
            0,
            &[""],
        ),
        (
            &["run", "scenarios/thesis/ch4-tube-nmpc.toml", "--quiet"],
            0,
            &[""],
        ),
        (
            &["run", "scenarios/thesis/ch3-formation.toml", "--quiet"],
            0,
            &[""],
        ),
        (
            &["run", "scenarios/thesis/ch6-five-agents.toml", "--quiet"],
            0,
            &[""],
        ),
        (&["translate", "-f", "F[0,1] p"], 0, &["", "/stats"]),
        (
            &["collective", "--words", "examples/my-words.json"],
            0,
            &[""],
        ),
        (&["formula", "G (p -> F q)", "--nnf"], 0, &[""]),
    ];
    for (args, code, closed) in runs {
        let mut all = args.to_vec();
        all.extend(["--format", "json"]);
        let s = run_json(&all, code);
        assert_matches_schema(&s);
        for pointer in closed {
            let mut t = s.clone();
            t.pointer_mut(pointer)
                .and_then(Value::as_object_mut)
                .unwrap_or_else(|| panic!("{args:?}: no object at {pointer:?}"))
                .insert("no_such_key".into(), 0.into());
            let caught = std::panic::catch_unwind(|| assert_matches_schema(&t));
            assert!(
                caught.is_err(),
                "{args:?}: {pointer:?} must refuse an unknown key"
            );
        }
    }
}

#[test]
fn words_in_summaries_match_the_word_schema() {
    let s = run_json(
        &[
            "check",
            "-f",
            "F red",
            "--word",
            "examples/w2.json",
            "--format",
            "json",
        ],
        0,
    );
    assert_matches_schema(&s);
    for (what, edit) in [
        ("a lasso without its period", "period"),
        ("a time as a number", "time"),
    ] {
        let mut t = s.clone();
        match edit {
            "period" => {
                t["word"].as_object_mut().expect("word").remove("period");
            }
            _ => t["word"]["prefix"][0]["time"] = 0.into(),
        }
        let caught = std::panic::catch_unwind(|| assert_matches_schema(&t));
        assert!(caught.is_err(), "the word schema must refuse {what}");
    }
}

/// The test cases of a JUnit file: `(class, name, failure message)`.
fn junit_cases(path: &std::path::Path) -> Vec<(String, String, Option<String>)> {
    let text = std::fs::read_to_string(path).expect("the JUnit file");
    let doc = roxmltree::Document::parse(&text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let cases: Vec<_> = root
        .descendants()
        .filter(|n| n.has_tag_name("testcase"))
        .map(|n| {
            let failure = n
                .children()
                .find(|c| c.has_tag_name("failure"))
                .map(|f| f.attribute("message").unwrap_or("").to_string());
            (
                n.attribute("classname").unwrap_or("").to_string(),
                n.attribute("name").unwrap_or("").to_string(),
                failure,
            )
        })
        .collect();
    let count = |attr: &str| -> usize {
        root.attribute(attr)
            .and_then(|v| v.parse().ok())
            .expect("a count")
    };
    assert_eq!(count("tests"), cases.len());
    assert_eq!(
        count("failures"),
        cases.iter().filter(|c| c.2.is_some()).count()
    );
    cases
}

/// A monitor scenario's verdict rows as JUnit expects them: one case per
/// check and semantics, failed exactly when the verdict was not the expected one.
fn expected_cases(summary: &Value) -> BTreeSet<(String, String, bool)> {
    summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .map(|c| {
            let name = format!(
                "{} ({})",
                c["name"].as_str().expect("name"),
                c["semantics"].as_str().expect("semantics")
            );
            ("formulas".to_string(), name, c["as_expected"] == false)
        })
        .collect()
}

#[test]
fn junit_has_one_case_per_check_and_the_failures_of_summary_json() {
    let dir = scratch("junit-monitor");
    let passing = root().join("scenarios/thesis/ex2.1-wts-runs.toml");
    let text = std::fs::read_to_string(&passing).expect("scenario");
    let failing = text.replacen("expect = \"violated\"", "expect = \"satisfied\"", 1);
    assert_ne!(failing, text);
    let failing = write(&dir, "failing.toml", &failing);
    for (scenario, code) in [(passing.display().to_string(), 0), (failing, 1)] {
        let xml = dir.join(format!("junit-{code}.xml"));
        let out = dir.join(format!("out-{code}"));
        let o = marmot(&[
            "run",
            &scenario,
            "--junit",
            xml.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert_eq!(o.status.code(), Some(code), "{}", stderr(&o));
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
        )
        .expect("JSON");
        let cases = junit_cases(&xml);
        let got: BTreeSet<_> = cases
            .iter()
            .map(|(class, name, failure)| (class.clone(), name.clone(), failure.is_some()))
            .collect();
        assert_eq!(got.len(), cases.len(), "case names are unique");
        assert_eq!(got, expected_cases(&summary));
        let failed = cases.iter().filter(|c| c.2.is_some()).count();
        assert_eq!(
            failed,
            summary["counts"]["unexpected"].as_u64().expect("count") as usize
        );
        assert_eq!(failed > 0, summary["passed"] == false);
        for (_, _, failure) in &cases {
            if let Some(message) = failure {
                assert!(message.contains("expected satisfied"), "{message}");
            }
        }
    }
}

#[test]
fn junit_of_check_is_one_case_failed_by_a_violation() {
    let dir = scratch("junit-check");
    let xml = dir.join("check.xml");
    let o = marmot(&[
        "check",
        "-f",
        "G (red -> G[0,2] !red)",
        "--word",
        "examples/w2.json",
        "--junit",
        xml.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let cases = junit_cases(&xml);
    assert_eq!(cases.len(), 1);
    assert!(
        cases[0]
            .2
            .as_deref()
            .is_some_and(|m| m.starts_with("violated")),
        "{cases:?}"
    );
}

/// `marmot run SCENARIO --junit --out`: the JUnit cases as
/// `(class, name, failed)` and `summary.json`.
fn junit_run(
    dir: &std::path::Path,
    name: &str,
    scenario: &str,
) -> (Vec<(String, String, bool)>, Value) {
    let xml = dir.join(format!("{name}.xml"));
    let out = dir.join(name);
    let o = marmot(&[
        "run",
        scenario,
        "--quiet",
        "--junit",
        xml.to_str().expect("utf-8"),
        "--out",
        out.to_str().expect("utf-8"),
    ]);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{name}: {}",
        stderr(&o)
    );
    let summary: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    let cases: Vec<_> = junit_cases(&xml)
        .into_iter()
        .map(|(class, name, failure)| (class, name, failure.is_some()))
        .collect();
    let names: BTreeSet<_> = cases.iter().map(|(c, n, _)| (c, n)).collect();
    assert_eq!(names.len(), cases.len(), "{name}: case names are unique");
    let failed = cases.iter().any(|c| c.2);
    assert_eq!(
        failed,
        summary["passed"] == false,
        "{name}: a failure iff not passed"
    );
    (cases, summary)
}

/// How many cases of `class` there are, and how many failed.
fn in_class(cases: &[(String, String, bool)], class: &str) -> (usize, usize) {
    let of: Vec<_> = cases.iter().filter(|c| c.0 == class).collect();
    (of.len(), of.iter().filter(|c| c.2).count())
}

/// tube-nmpc's test classes (Problem 4.1's constraint families and the
/// tube) and their violation counts in summary.json's `agents[].violations`.
const TUBE_FAMILIES: [(&str, &str); 6] = [
    ("state set", "state"),
    ("velocity set", "velocity"),
    ("input set", "input"),
    ("connectivity", "connectivity"),
    ("collision", "collision"),
    ("tube", "tube"),
];

/// A failing case as summary.json (and the scenario) predict it: its class
/// (empty: any), a part of its name, and a part of its failure message.
type Expected = (String, String, String);

/// A shipped scenario made to fail by replacing `from` with `to`, and the
/// failures its summary.json (and its TOML) predict.
struct Failing {
    scenario: &'static str,
    from: &'static str,
    to: &'static str,
    expected: fn(&Value, &toml::Table) -> Vec<Expected>,
}

const FAILING: [Failing; 4] = [
    // A disturbance ten times the bound the tube is designed for (4.2).
    Failing {
        scenario: "scenarios/thesis/ch4-tube-nmpc.toml",
        from: "w = [\"0.3*cos(t)\", \"0.2*cos(2*t)\"]",
        to: "w = [\"3*cos(t)\", \"2*cos(2*t)\"]",
        expected: tube_failures,
    },
    // A bound on every state and input that the formation's positions exceed.
    Failing {
        scenario: "scenarios/thesis/ch3-formation.toml",
        from: "atol = 1e-8\n",
        to: "atol = 1e-8\nbound = 3.0\n",
        expected: formation_failures,
    },
    // Agent 2's task cannot hold: no run, so no agent is simulated.
    Failing {
        scenario: "scenarios/thesis/ch6-five-agents.toml",
        from: "formula = \"F[0.0012,0.0017] meet21\"",
        to: "formula = \"meet21 && !meet21\"",
        expected: coupled_failures,
    },
    // robot1 cannot reach B within a second.
    Failing {
        scenario: "scenarios/navigation-tube.toml",
        from: "formula = \"F[0,40] b\"",
        to: "formula = \"F[0,1] b\"",
        expected: navigation_failures,
    },
];

fn tube_failures(s: &Value, _: &toml::Table) -> Vec<Expected> {
    let mut out = Vec::new();
    for a in s["agents"].as_array().expect("agents") {
        let label = a["label"].as_str().expect("label");
        for (class, key) in TUBE_FAMILIES {
            let n = a["violations"][key].as_u64().expect("count");
            if n > 0 {
                let message = format!("robot {label}: {class}: {n} violating sample(s)");
                out.push((class.into(), format!("robot {label}"), message));
            }
        }
    }
    out
}

fn formation_failures(s: &Value, _: &toml::Table) -> Vec<Expected> {
    let counted = [
        ("envelopes", "distance errors (3.10)", "distance_envelope"),
        (
            "envelopes",
            "orientation errors (3.11)",
            "orientation_envelope",
        ),
        (
            "constraints",
            "collision and connectivity (3.8)",
            "collision_connectivity",
        ),
        ("constraints", "bounded signals", "unbounded"),
    ];
    let mut out: Vec<Expected> = counted
        .iter()
        .filter_map(|&(class, name, key)| {
            let n = s["violations"][key].as_u64().expect(key);
            (n > 0).then(|| {
                (
                    class.into(),
                    name.into(),
                    format!("{n} violating sample(s)"),
                )
            })
        })
        .collect();
    if let Some(stop) = s["stopped"].as_str() {
        out.push(("simulation".into(), "reached the end".into(), stop.into()));
    }
    out
}

fn coupled_failures(s: &Value, toml: &toml::Table) -> Vec<Expected> {
    if !s["synthesis"]["runs"].is_null() {
        return Vec::new();
    }
    let agents = toml["agents"].as_array().expect("agents");
    let tasks = agents.iter().enumerate().map(|(i, a)| {
        let formula = a["formula"].as_str().expect("formula");
        let name = format!("agent {}: {formula}", i + 1);
        ("tasks".into(), name, "not simulated: no runs".into())
    });
    std::iter::once((
        "synthesis".into(),
        "a run for every agent".into(),
        "found runs".into(),
    ))
    .chain(tasks)
    .collect()
}

/// Each robot Algorithm 3 left unplanned, and each failure of the final
/// check, in the case of any class that names it.
fn navigation_failures(s: &Value, _: &toml::Table) -> Vec<Expected> {
    let unplanned = s["algorithm3"]["robots"]
        .as_array()
        .expect("robots")
        .iter()
        .filter(|r| r["treatment"] == "unplanned")
        .map(|r| {
            let robot = r["robot"].as_str().expect("robot");
            ("planning".into(), robot.into(), "no accepting run".into())
        });
    let checked = s["verification"]["failures"]
        .as_array()
        .expect("failures")
        .iter()
        .map(|f| {
            (
                String::new(),
                String::new(),
                f.as_str().expect("text").into(),
            )
        });
    unplanned.chain(checked).collect()
}

#[test]
fn junit_failures_of_every_simulating_kind_are_the_failures_of_summary_json() {
    let dir = scratch("junit-failing");
    for (k, f) in FAILING.iter().enumerate() {
        let text = std::fs::read_to_string(root().join(f.scenario)).expect("scenario");
        let edited = text.replacen(f.from, f.to, 1);
        assert_ne!(edited, text, "{}: the edit applies", f.scenario);
        let toml: toml::Table = toml::from_str(&edited).expect("TOML");
        let scenario = write(&dir, &format!("failing-{k}.toml"), &edited);
        let xml = dir.join(format!("failing-{k}.xml"));
        let out = dir.join(format!("failing-{k}"));
        let o = marmot(&[
            "run",
            &scenario,
            "--quiet",
            "--junit",
            xml.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ]);
        assert_eq!(o.status.code(), Some(1), "{}: {}", f.scenario, stderr(&o));
        let summary: Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
        )
        .expect("JSON");
        assert_eq!(
            (&summary["passed"], &summary["exit_code"]),
            (&false.into(), &1.into())
        );
        let cases = junit_cases(&xml);
        let mut failed: Vec<_> = cases
            .iter()
            .filter_map(|(c, n, m)| m.as_ref().map(|m| (c, n, m)))
            .collect();
        let expected = (f.expected)(&summary, &toml);
        assert!(!expected.is_empty(), "{}: the variant fails", f.scenario);
        assert_eq!(failed.len(), expected.len(), "{}: {failed:?}", f.scenario);
        for (class, name, message) in &expected {
            let at = failed
                .iter()
                .position(|(c, n, m)| {
                    (class.is_empty() || *c == class)
                        && n.contains(name.as_str())
                        && m.contains(message.as_str())
                })
                .unwrap_or_else(|| {
                    panic!(
                        "{}: no failing case {class}/{name}: {message} in {failed:?}",
                        f.scenario
                    )
                });
            failed.remove(at);
        }
    }
}

#[test]
fn junit_of_every_other_kind_has_its_families_and_the_failures_of_summary_json() {
    let dir = scratch("junit-kinds");

    // tube-nmpc: per agent the six constraint families of Problem 4.1 and
    // the tube, failed exactly where summary.json counts violations.
    let (cases, s) = junit_run(&dir, "tube-nmpc", "scenarios/thesis/ch4-tube-nmpc.toml");
    let agents = s["agents"].as_array().expect("agents");
    assert_eq!(cases.len(), 6 * agents.len());
    for a in agents {
        let label = a["label"].as_str().expect("label");
        for (class, key) in TUBE_FAMILIES {
            let case = cases
                .iter()
                .find(|c| c.0 == class && c.1 == format!("robot {label}"))
                .unwrap_or_else(|| panic!("no case {class} for robot {label}"));
            let violated = a["violations"][key].as_u64().expect("count") > 0;
            assert_eq!(case.2, violated, "{class}, robot {label}");
        }
    }

    // formation: the guarantees of Theorem 3.1 and the simulation's end.
    let (cases, s) = junit_run(&dir, "formation", "scenarios/thesis/ch3-formation.toml");
    let v = &s["violations"];
    let count = |k: &str| v[k].as_u64().expect(k) as usize;
    assert_eq!(
        in_class(&cases, "envelopes").1,
        usize::from(count("distance_envelope") > 0)
            + usize::from(count("orientation_envelope") > 0)
    );
    assert_eq!(in_class(&cases, "envelopes").0, 2);
    assert_eq!(
        in_class(&cases, "constraints"),
        (
            2,
            usize::from(count("collision_connectivity") > 0) + usize::from(count("unbounded") > 0)
        )
    );
    assert_eq!(
        in_class(&cases, "simulation"),
        (1, usize::from(!s["stopped"].is_null()))
    );
    assert_eq!(cases.len(), 5);

    // coupled-abstraction: the synthesis, then each agent's task.
    let (cases, s) = junit_run(&dir, "coupled", "scenarios/thesis/ch6-five-agents.toml");
    let agents = s["agents"].as_u64().expect("agents") as usize;
    let no_runs = s["synthesis"]["runs"].is_null();
    assert_eq!(in_class(&cases, "synthesis"), (1, usize::from(no_runs)));
    assert_eq!(
        in_class(&cases, "tasks"),
        (agents, if no_runs { agents } else { 0 })
    );
    assert_eq!(cases.len(), 1 + agents);

    // navigation: per robot its plan and four check families, per pair of
    // robots its collisions; failed iff the final check found failures.
    let (cases, s) = junit_run(&dir, "navigation", "scenarios/thesis/ch7-nexus.toml");
    let robots = s["plans"].as_array().expect("plans").len();
    let pairs = s["verification"]["pairs"].as_array().expect("pairs").len();
    for class in ["planning", "tasks", "regions", "inputs", "workspace"] {
        assert_eq!(in_class(&cases, class).0, robots, "{class}");
    }
    assert_eq!(in_class(&cases, "collisions").0, pairs);
    assert_eq!(cases.len(), 5 * robots + pairs);
    let found = s["verification"]["failures"].as_array().expect("failures");
    assert_eq!(cases.iter().any(|c| c.2), !found.is_empty());

    // timed-plan: each agent's task and the team's, all met by a plan or all
    // failed without one; Example 5.1 has none under the weak semantics.
    let text = std::fs::read_to_string(root().join("scenarios/thesis/ex5.1-timed-plan.toml"))
        .expect("scenario");
    let weak = text.replacen("\nsemantics = \"strict\"\n", "\nsemantics = \"weak\"\n", 1);
    assert_ne!(weak, text);
    let weak = write(&dir, "weak.toml", &weak);
    for (name, scenario) in [
        ("timed-plan", "scenarios/thesis/ex5.1-timed-plan.toml"),
        ("timed-plan-weak", weak.as_str()),
    ] {
        let (cases, s) = junit_run(&dir, name, scenario);
        let tasks =
            s["agents"].as_array().expect("agents").len() + usize::from(!s["team"].is_null());
        let failed = if s["status"] == "satisfiable" {
            0
        } else {
            tasks
        };
        assert_eq!(in_class(&cases, "tasks"), (tasks, failed), "{name}");
        assert_eq!(cases.len(), tasks, "{name}");
        if name.ends_with("weak") {
            assert_eq!(
                s["status"], "unsatisfiable",
                "the weak semantics has no plan"
            );
        }
    }
}

/// A long run whose progress lines are read: the command line (from the
/// repository's root; `--out DIR` is added), the interval asked of
/// `MARMOT_PROGRESS_MS`, the stage whose count is followed and its unit,
/// where `summary.json` holds that count's total (a JSON pointer) when it
/// does, and lines standard error must hold besides progress.
struct Long {
    args: [&'static str; 2],
    every_ms: u32,
    stage: &'static str,
    unit: &'static str,
    total: Option<&'static str>,
    lines: &'static [&'static str],
}

/// The long kinds, each with its cheapest shipped scenario that lasts
/// long enough to print, and `marmot deploy`.
const LONG: [Long; 5] = [
    Long {
        args: ["run", "scenarios/thesis/ch3-formation.toml"],
        every_ms: 50,
        stage: "simulating the closed loop (3.12)",
        unit: "samples",
        total: Some("/samples"),
        lines: &["warning: the sensing radii give the edges"],
    },
    // Every shipped tube-NMPC run ends within 0.2 s in debug (ch4: 0.1 s,
    // App. D: 0.15 s, App. E: 0.04 s): too few 50 ms intervals to be sure
    // of a line, so this one asks for a line every 10 ms. The thesis's
    // numbers it reproduces are notes, those it does not are warnings.
    Long {
        args: ["run", "scenarios/thesis/ch4-tube-nmpc.toml"],
        every_ms: 10,
        stage: "closed loop (decentralized tube NMPC)",
        unit: "periods",
        total: Some("/simulation/periods"),
        lines: &[
            "note: thesis tube radius 0.3: reproduced from the given constants",
            "note: thesis tightened input set [-1.075, 1.075]: reproduced",
            "warning: agent 3: the thesis prints -1.9 <= e_2 <= 1.9",
        ],
    },
    // The layers of T_p: the scenario's `product_steps`, in no summary key.
    Long {
        args: ["run", "scenarios/thesis/ch6-five-agents.toml"],
        every_ms: 50,
        stage: "exploring the product T_p (Table 6.1)",
        unit: "layers",
        total: None,
        lines: &[],
    },
    // The execution's periods, in no summary key.
    Long {
        args: ["run", "scenarios/navigation-tube.toml"],
        every_ms: 50,
        stage: "plans done; execution 1 of the team (Algorithm 3)",
        unit: "periods",
        total: None,
        lines: &[],
    },
    // The periods the whole team has done, read from the agents' lines.
    Long {
        args: ["deploy", "scenarios/thesis/ch4-tube-nmpc.toml"],
        every_ms: 50,
        stage: "the agents' closed loop (Section 4.3.2)",
        unit: "periods",
        total: Some("/simulation/periods"),
        lines: &["note: thesis tube radius 0.3: reproduced from the given constants"],
    },
];

/// Runs `args` with a progress line every `every_ms`, expecting exit 0.
fn run_long(args: &[&str], every_ms: u32) -> std::process::Output {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_marmot"))
        .args(args)
        .current_dir(root())
        .env("MARMOT_PROGRESS_MS", every_ms.to_string())
        .output()
        .expect("marmot runs");
    assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr(&o));
    o
}

/// A warning or a note: what standard error holds besides progress.
fn warning_or_note(line: &str) -> bool {
    line.starts_with("warning: ") || line.starts_with("note: ")
}

/// The `(done, total)` of the progress lines `title: stage: done/total
/// unit (T s)` of `case`'s stage; every other line must be progress of
/// `title` too, or a warning or a note.
fn counts(err: &str, title: &str, case: &Long) -> Vec<(u64, u64)> {
    let mut counts = Vec::new();
    for line in err.lines().filter(|l| !warning_or_note(l)) {
        let body = line
            .strip_prefix(title)
            .and_then(|l| l.strip_prefix(": "))
            .and_then(|l| l.strip_suffix(" s)"))
            .and_then(|l| l.rsplit_once(" (").map(|(b, t)| (b, t.parse::<f64>())))
            .filter(|(_, t)| t.is_ok())
            .unwrap_or_else(|| panic!("not a progress line of {title}: {line}"));
        let Some(count) = body
            .0
            .strip_prefix(case.stage)
            .and_then(|c| c.strip_prefix(": "))
        else {
            continue;
        };
        let count = count
            .strip_suffix(case.unit)
            .and_then(|c| c.strip_suffix(' '))
            .and_then(|c| c.split_once('/'))
            .unwrap_or_else(|| panic!("no {} count: {line}", case.unit));
        counts.push((
            count.0.parse().expect("done"),
            count.1.parse().expect("total"),
        ));
    }
    counts
}

#[test]
fn long_runs_report_progress_on_stderr_unless_quiet() {
    for case in &LONG {
        let [command, scenario] = case.args;
        let out = scratch(&format!(
            "progress-{command}-{}",
            scenario.replace('/', "-")
        ));
        let out_arg = out.display().to_string();
        let o = run_long(&[command, scenario, "--out", &out_arg], case.every_ms);
        let err = stderr(&o);
        let title = format!("marmot {command} {scenario}");
        let counts = counts(&err, &title, case);
        assert!(!counts.is_empty(), "no {} count: {err}", case.unit);
        // Never more than the total, the same total throughout, never back.
        let total = counts[0].1;
        assert!(
            counts.iter().all(|&(d, t)| d <= t && t == total),
            "{counts:?}"
        );
        assert!(counts.windows(2).all(|w| w[0].0 <= w[1].0), "{counts:?}");
        if let Some(pointer) = case.total {
            let summary = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
            let summary: Value = serde_json::from_str(&summary).expect("JSON");
            assert_eq!(
                summary.pointer(pointer).and_then(Value::as_u64),
                Some(total),
                "{pointer}"
            );
        }
        for line in case.lines {
            assert!(err.lines().any(|l| l.starts_with(line)), "{line}: {err}");
        }
        assert!(
            !err.lines()
                .any(|l| l.starts_with("warning: ") && l.contains("reproduced")),
            "a confirmation printed as a warning: {err}"
        );
        assert!(
            !stdout(&o).contains(&title),
            "progress stays off standard output"
        );
        let quiet = run_long(&[command, scenario, "--quiet"], case.every_ms);
        let quiet_err = stderr(&quiet);
        assert!(
            quiet_err.lines().all(warning_or_note),
            "--quiet prints no progress, only the warnings and notes: {quiet_err}"
        );
        for line in case.lines {
            assert!(
                quiet_err.lines().any(|l| l.starts_with(line)),
                "{line}: {quiet_err}"
            );
        }
    }
}

#[test]
fn options_a_kind_ignores_are_refused() {
    for (scenario, option, value) in [
        (
            "scenarios/thesis/ch3-formation.toml",
            "--semantics",
            "strict",
        ),
        ("scenarios/thesis/ch4-tube-nmpc.toml", "--max-states", "10"),
        ("scenarios/thesis/ex2.1-wts-runs.toml", "--max-memory", "10"),
    ] {
        let err = common::bad(&["run", scenario, option, value]);
        assert!(
            err.contains(&format!("option {option} does not apply to kind")),
            "{err}"
        );
    }
}

#[test]
fn options_a_command_ignores_are_refused() {
    let refused = [
        // Nothing is checked, so there is no JUnit case to write.
        (
            &["formula", "F[0,1] p", "--junit", "x.xml"][..],
            "'--junit'",
        ),
        (
            &["translate", "-f", "F[0,1] p", "--junit", "x.xml"][..],
            "'--junit'",
        ),
        (
            &[
                "collective",
                "--words",
                "examples/words.json",
                "--junit",
                "x.xml",
            ][..],
            "'--junit'",
        ),
        (
            &[
                "check",
                "--batch",
                "examples/lines.jsonl",
                "--junit",
                "x.xml",
            ][..],
            "--junit",
        ),
        // The log options without a log.
        (
            &[
                "check",
                "-f",
                "F p",
                "--word",
                "examples/trace.json",
                "--prop",
                "p=x < 1",
            ][..],
            "--prop applies to --log only",
        ),
        (
            &[
                "check",
                "--batch",
                "examples/lines.jsonl",
                "--prop",
                "p=x < 1",
            ][..],
            "--prop applies to --log only",
        ),
        (
            &[
                "check",
                "-f",
                "F p",
                "--word",
                "examples/w2.json",
                "--run",
                "s0 (s1)",
            ][..],
            "--run applies to --wts only",
        ),
        (
            &[
                "check",
                "-f",
                "F near",
                "--log",
                "examples/pose.mcap",
                "--topic",
                "/robot1/pose",
                "--prop",
                "near=pose_position_x < 1",
                "--time",
                "t",
            ][..],
            "--time names a CSV log's time column",
        ),
    ];
    for (args, expected) in refused {
        let err = common::bad(args);
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}

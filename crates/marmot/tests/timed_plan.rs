//! `kind = "timed-plan"` and `marmot collective`: plans re-checked here from
//! the summary alone, unsatisfiable answers with their reason, located errors.

mod common;

use common::{bad, json, marmot, scratch, stderr, write};
use mitl::{check, parse, Semantics, Verdict};

fn word(v: &serde_json::Value) -> mitl::TimedWord {
    let dir = scratch("timed-plan-word");
    let path = write(&dir, "w.json", &v.to_string());
    let o = marmot(&["check", "--formula", "true", "--word", &path]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let t = |s: &serde_json::Value| s.as_str().expect("exact time").parse().expect("time");
    let letters = |k: &str| -> Vec<mitl::Letter> {
        v[k].as_array()
            .map(|ls| {
                ls.iter()
                    .map(|l| {
                        let props: Vec<String> = l["props"]
                            .as_array()
                            .expect("props")
                            .iter()
                            .map(|p| p.as_str().expect("atom").to_string())
                            .collect();
                        mitl::Letter::new(props, t(&l["time"]))
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    mitl::TimedWord::lasso(letters("prefix"), letters("cycle"), t(&v["period"])).expect("a lasso")
}

#[test]
fn example_5_1_plan_reproduces_the_thesis_runs_and_satisfies_every_task() {
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex5.1-timed-plan.toml",
        "--format",
        "json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["status"], "satisfiable");
    assert_eq!(s["makespan"], "7");
    let states = |agent: &str| -> Vec<String> {
        let run = &s["runs"][agent];
        ["prefix", "cycle"]
            .iter()
            .flat_map(|k| run[k].as_array().expect("visits").iter())
            .map(|v| {
                format!(
                    "{}@{}",
                    v["state"].as_str().expect("state"),
                    v["time"].as_str().expect("time")
                )
            })
            .collect()
    };
    // The thesis's r1 and r2 of Example 5.1, up to t = 5.
    assert_eq!(
        states("agent1")[..5],
        ["pi1@0", "pi2@1", "pi3@2.5", "pi2@3", "pi1@5"]
    );
    assert_eq!(
        states("agent2")[..5],
        ["pi1@0", "pi2@2", "pi3@2.5", "pi2@4.5", "pi3@5"]
    );
    let strict = |f: &str, w: &serde_json::Value| {
        check(&parse(f).expect("formula"), &word(w), Semantics::Strict).expect("lasso")
            == Verdict::Satisfied
    };
    assert!(strict("G F[0,10] green", &s["words"]["agent1"]));
    assert!(strict("G (red -> G[0,2] !red)", &s["words"]["agent2"]));
    assert!(strict("G F[0,5] (green && red)", &s["team_word"]));
    assert!(s["stats"]["global_product"]["states"]
        .as_u64()
        .is_some_and(|n| n > 0));
}

#[test]
fn unsatisfiable_tasks_exit_1_and_name_the_empty_product() {
    let dir = scratch("timed-plan-unsat");
    let file = write(
        &dir,
        "p.toml",
        r#"kind = "timed-plan"
team = "F[0,1] (p && q)"
[[agents]]
name = "a"
formula = "G F p"
initial = ["s0"]
states = [{ name = "s0", labels = ["p"] }, { name = "s1" }]
transitions = [{ from = "s0", to = "s1", weight = 1 }, { from = "s1", to = "s0", weight = 1 }]
[[agents]]
name = "b"
formula = "G F q"
initial = ["t0"]
states = [{ name = "t0" }, { name = "t1", labels = ["q"] }]
transitions = [{ from = "t0", to = "t1", weight = 2 }, { from = "t1", to = "t0", weight = 2 }]
"#,
    );
    let o = marmot(&["run", &file, "--format", "json"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["status"], "unsatisfiable");
    assert!(
        s["reason"]
            .as_str()
            .expect("reason")
            .contains("team formula"),
        "{}",
        s["reason"]
    );
    let solo = file.replace("p.toml", "q.toml");
    std::fs::write(
        &solo,
        std::fs::read_to_string(&file)
            .expect("read")
            .replace("formula = \"G F q\"", "formula = \"G !q && F q\""),
    )
    .expect("write");
    let s = json(&marmot(&["run", &solo, "--format", "json"]));
    assert!(
        s["reason"].as_str().expect("reason").contains("agent `b`"),
        "{}",
        s["reason"]
    );
}

#[test]
fn bad_scenarios_are_located_errors() {
    let dir = scratch("timed-plan-bad");
    let base = |formula: &str, extra: &str| {
        format!(
            "kind = \"timed-plan\"\n{extra}[[agents]]\nname = \"a\"\nformula = \"{formula}\"\ninitial = [\"s0\"]\nstates = [{{ name = \"s0\", labels = [\"p\"] }}]\ntransitions = [{{ from = \"s0\", to = \"s0\", weight = 1 }}]\n"
        )
    };
    let err = bad(&["run", &write(&dir, "a.toml", &base("G F blue", ""))]);
    assert!(
        err.contains("a.toml:4:11") && err.contains("`blue`"),
        "{err}"
    );
    let err = bad(&["run", &write(&dir, "b.toml", &base("G F (p", ""))]);
    assert!(err.contains("b.toml:4:"), "{err}");
    let err = bad(&[
        "run",
        &write(&dir, "c.toml", &base("G p", "team = \"F r\"\n")),
    ]);
    assert!(err.contains("c.toml:2:") && err.contains("team"), "{err}");
    let err = bad(&["run", &write(&dir, "d.toml", &base("G p", "colour = 1\n"))]);
    assert!(err.contains("unknown field `colour`"), "{err}");
    let err = bad(&[
        "run",
        &write(
            &dir,
            "e.toml",
            &base("G p", "").replace("to = \"s0\"", "to = \"s9\""),
        ),
    ]);
    assert!(
        err.contains("e.toml:7:16") && err.contains("`s9` is not a state"),
        "{err}"
    );
    let err = bad(&[
        "run",
        &write(
            &dir,
            "g.toml",
            &base("G p", "").replace("weight = 1", "weight = 0"),
        ),
    ]);
    assert!(
        err.contains("g.toml:7:16") && err.contains("weight 0"),
        "{err}"
    );
    let err = bad(&[
        "run",
        &write(
            &dir,
            "h.toml",
            &base("G p", "").replace("initial = [\"s0\"]", "initial = [\"s0\", \"s7\"]"),
        ),
    ]);
    assert!(
        err.contains("h.toml:5:18") && err.contains("`s7` is not a state"),
        "{err}"
    );
    let err = bad(&[
        "run",
        &write(&dir, "f.toml", &base("G F p", "")),
        "--max-states",
        "0",
    ]);
    assert!(err.contains("exceeds 0 states"), "{err}");
    let err = bad(&[
        "run",
        &write(&dir, "f.toml", &base("G F p", "")),
        "--max-memory",
        "0",
    ]);
    for part in ["memory budget of 0 bytes", "--max-memory", "`max_memory`"] {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
}

#[test]
fn collective_composes_the_thesis_words() {
    let dir = scratch("collective");
    let words = write(
        &dir,
        "words.json",
        r#"{"a1": {"cycle": [{"props": ["green"], "time": 0}, {"time": 1}, {"time": 2.5}, {"time": 3}], "period": 5},
            "a2": {"prefix": [{"time": 0}], "cycle": [{"time": 2}, {"props": ["red"], "time": 2.5}], "period": 2.5}}"#,
    );
    let o = marmot(&["collective", "--words", &words, "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let w = &json(&o)["collective_word"];
    let letters: Vec<String> = ["prefix", "cycle"]
        .iter()
        .flat_map(|k| w[k].as_array().expect("letters").iter())
        .map(|l| format!("{}{}", l["props"], l["time"].as_str().expect("time")))
        .collect();
    let thesis = [
        r#"["green"]0"#,
        "[]1",
        "[]2",
        r#"["red"]2.5"#,
        r#"["red"]3"#,
        "[]4.5",
        r#"["green","red"]5"#,
    ];
    assert_eq!(letters[..7], thesis, "the thesis's w_G of Example 5.1");
    assert_eq!(w["period"], "5");
    let bad_words = write(
        &dir,
        "bad.json",
        r#"{"a": {"prefix": [{"time": 1}, {"time": 0}]}}"#,
    );
    let err = bad(&["collective", "--words", &bad_words]);
    // Located at the end of agent a's word.
    assert!(
        err.contains("bad.json:1:45: prefix letter 1: time 0 is not after"),
        "{err}"
    );
}

#[test]
fn run_help_lists_every_kind_and_the_scope_of_max_states() {
    let o = marmot(&["run", "--help"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let help = common::stdout(&o).replace('\n', " ");
    let kinds = [
        "monitor",
        "formation",
        "timed-plan",
        "tube-nmpc",
        "coupled-abstraction",
    ];
    for kind in kinds {
        assert!(help.contains(kind), "`{kind}` missing from: {help}");
    }
    let max = help
        .split("--max-states")
        .nth(1)
        .expect("--max-states is documented");
    assert!(
        max.contains("timed-plan") && max.contains("coupled-abstraction"),
        "{max}"
    );
}

/// Times without a common tick of at most 2^32 - 1 per time are located at
/// the time at fault, with the tick they need and the limit.
#[test]
fn times_without_a_common_tick_are_explained() {
    let dir = scratch("timed-plan-ticks");
    let scenario = |formula: &str, w1: &str, w2: &str| {
        format!(
            "kind = \"timed-plan\"\n[[agents]]\nname = \"a\"\nformula = \"{formula}\"\ninitial = [\"s0\"]\nstates = [{{ name = \"s0\", labels = [\"p\"] }}, {{ name = \"s1\" }}]\ntransitions = [\n  {{ from = \"s0\", to = \"s1\", weight = {w1} }},\n  {{ from = \"s1\", to = \"s0\", weight = {w2} }},\n]\n"
        )
    };
    // 1000003 and 999983 are primes: the tick is 1/999985999949, and the
    // bound 10 is 9999859999490 ticks, above 2^32 - 1.
    let text = scenario("G F[0,10] p", "\"1/1000003\"", "\"1/999983\"");
    let err = bad(&["run", &write(&dir, "primes.toml", &text)]);
    for part in [
        "primes.toml:4:11",
        "1/999985999949",
        "9999859999490 ticks",
        "4294967295",
        "the weight of s0 -> s1 of agent `a` `1/1000003` (",
        "primes.toml:8:3",
    ] {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
    let text = scenario("G F[0,10] p", "\"0.1234567890123456789\"", "1");
    let err = bad(&["run", &write(&dir, "decimal.toml", &text)]);
    for part in [
        "decimal.toml:4:11",
        "1/10000000000000000000",
        "100000000000000000000 ticks",
        "decimal.toml:8:3",
    ] {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
    // 2^64 and 3^40 are coprime: their product exceeds i128.
    let text = scenario(
        "G F[0,10] p",
        "\"1/18446744073709551616\"",
        "\"1/12157665459056928801\"",
    );
    let err = bad(&["run", &write(&dir, "huge.toml", &text)]);
    for part in ["huge.toml:9:3", "exceeds 2^127", "`1/12157665459056928801`"] {
        assert!(err.contains(part), "`{part}` missing: {err}");
    }
    // A common tick of 1/1000003 is fine.
    let text = scenario("G F[0,10] p", "\"1/1000003\"", "1");
    let o = marmot(&["run", &write(&dir, "fine.toml", &text), "--max-states", "1"]);
    let err = stderr(&o);
    assert!(
        err.contains("exceeds 1 states") && !err.contains("need a tick"),
        "{err}"
    );
}

/// The summary reports β and the optimal cost `prefix + β · cycle`, exactly.
#[test]
fn the_summary_reports_beta_and_the_cost() {
    let dir = scratch("timed-plan-cost");
    let text =
        std::fs::read_to_string(common::root().join("scenarios/thesis/ex5.1-timed-plan.toml"))
            .expect("scenario");
    let text = text.replacen(
        "kind = \"timed-plan\"",
        "kind = \"timed-plan\"\nbeta = \"1/3\"",
        1,
    );
    let o = marmot(&["run", &write(&dir, "beta.toml", &text), "--format", "json"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let s = json(&o);
    assert_eq!(s["beta"], "1/3");
    let time = |k: &str| -> mitl::Time {
        s[k].as_str()
            .unwrap_or_else(|| panic!("{k}: {}", s[k]))
            .parse()
            .expect("exact time")
    };
    let (prefix, cycle, cost) = (
        time("prefix_duration"),
        time("cycle_duration"),
        time("cost"),
    );
    // 3 · cost = 3 · prefix + cycle.
    assert_eq!(
        cost.checked_mul_int(3),
        prefix
            .checked_mul_int(3)
            .and_then(|p| p.checked_add(&cycle)),
        "cost {cost}, prefix {prefix}, cycle {cycle}"
    );
    let o = marmot(&[
        "run",
        "scenarios/thesis/ex5.1-timed-plan.toml",
        "--format",
        "json",
    ]);
    let s = json(&o);
    assert_eq!(
        (s["beta"].as_str(), s["cost"].as_str()),
        (Some("1"), Some("7"))
    );
}

/// `tck = true`, with and without the team task: every `summary.json` `tck`
/// command names labels that its file declares, and `tck-zone` finds every
/// product non-empty, as the planner finds the problem satisfiable (the
/// global product without a team task was always empty before).
#[test]
fn every_tck_export_declares_its_labels_and_agrees_with_the_plan() {
    let base =
        std::fs::read_to_string(common::root().join("scenarios/thesis/ex5.1-timed-plan.toml"))
            .expect("scenario");
    let with_tck = base.replace(
        "\nsemantics = \"strict\"",
        "\nsemantics = \"strict\"\ntck = true",
    );
    let without_team: String = with_tck
        .lines()
        .filter(|l| !l.starts_with("team = "))
        .collect::<Vec<_>>()
        .join("\n");
    for (name, text) in [("with-team", &with_tck), ("without-team", &without_team)] {
        let dir = scratch(&format!("tck-labels-{name}"));
        let file = write(&dir, "plan.toml", text);
        let out = dir.join("out");
        let o = marmot(&["run", &file, "--out", out.to_str().expect("utf-8")]);
        assert_eq!(o.status.code(), Some(0), "{name}: {}", stderr(&o));
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join("summary.json")).expect("summary"),
        )
        .expect("JSON");
        let commands = summary["tck"].as_object().expect("tck commands");
        assert_eq!(commands.len(), 3, "{name}: {commands:?}");
        for (file, command) in commands {
            let command = command.as_str().expect("command");
            let words: Vec<&str> = command.split_whitespace().collect();
            let (labels, path) = match words.as_slice() {
                ["tck-liveness", "-a", "couvscc", "-l", labels, path] => (*labels, *path),
                _ => panic!("{name}: {command}"),
            };
            assert_eq!(path, format!("products/{file}"));
            let text = std::fs::read_to_string(out.join(path)).expect("export");
            let system = tck_zone::parse(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
            let labels: Vec<String> = labels.split(',').map(String::from).collect();
            for label in &labels {
                assert!(
                    system
                        .processes
                        .iter()
                        .flat_map(|p| &p.locations)
                        .any(|l| l.labels.contains(label)),
                    "{name}: {file}: `{label}` is declared by no location"
                );
            }
            let report = tck_zone::check(&text, &labels, 1_000_000).expect("decided");
            assert_eq!(
                report.verdict,
                tck_zone::Verdict::NonEmpty,
                "{name}: {file}"
            );
        }
    }
}
